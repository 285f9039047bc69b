//! Training the translation model and measuring it as the paper does
//! (§IV-A): 5-fold cross-validated exact match, repeated, mean ± sd.
//!
//! Ours, after the authors' earlier code (design note §4): one pair per
//! update (batch 1, pairs in a fresh random order each pass), Adam at
//! 10⁻³, teacher forcing with probability ½ per sequence, a number of
//! updates rather than the paper's unexplained "5000 epochs"; both
//! vocabularies from every pair before the split (so a word only a test
//! sentence has keeps its first embedding). Gradients are clipped to a
//! global norm of 5 (ours).

use rand::Rng;
use rand::seq::SliceRandom;

use super::model::{Layout, Sizes, backward, decode, forward};
use super::vocab::{Vocab, tokens};
use crate::Interrupt;

/// A word's pre-trained vector, where there is one (GloVe's).
pub type Pretrained = dyn Fn(&str) -> Option<Vec<f64>>;

/// A sentence and the symbols it means.
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    pub source: String,
    pub target: Vec<String>,
}

#[derive(Debug, Clone)]
pub struct TrainSettings {
    pub embedding: usize,
    pub hidden: usize,
    pub updates: usize,
    pub learning_rate: f64,
    pub teacher_forcing: f64,
    pub clip_norm: f64,
    pub interrupt: Interrupt,
}

impl Default for TrainSettings {
    /// The paper's sizes (50, 256) and the earlier code's 10,000 updates.
    fn default() -> Self {
        Self {
            embedding: 50,
            hidden: 256,
            updates: 10_000,
            learning_rate: 1e-3,
            teacher_forcing: 0.5,
            clip_norm: 5.0,
            interrupt: Interrupt::never(),
        }
    }
}

/// A trained model with its vocabularies.
#[derive(Debug, Clone)]
pub struct Translator {
    pub source: Vocab,
    pub target: Vocab,
    pub layout: Layout,
    pub params: Vec<f64>,
    /// The longest decoding.
    pub max_len: usize,
    /// Mean loss of each tenth of the updates.
    pub losses: Vec<f64>,
    /// Words that started from a pre-trained vector.
    pub pretrained_words: usize,
}

impl Translator {
    /// The symbols `text` means, with the attention of each output step.
    pub fn translate(&self, text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
        let (ids, attention) = decode(
            &self.params,
            &self.layout,
            &self.source.source(text),
            self.max_len,
        );
        (
            ids.iter().map(|&i| self.target.words[i].clone()).collect(),
            attention,
        )
    }
}

/// Adam on a flat vector.
struct Adam {
    m: Vec<f64>,
    v: Vec<f64>,
    t: i32,
    lr: f64,
}

impl Adam {
    fn step(&mut self, params: &mut [f64], grad: &[f64]) {
        const B1: f64 = 0.9;
        const B2: f64 = 0.999;
        self.t += 1;
        let (c1, c2) = (1.0 - B1.powi(self.t), 1.0 - B2.powi(self.t));
        for i in 0..params.len() {
            self.m[i] = B1 * self.m[i] + (1.0 - B1) * grad[i];
            self.v[i] = B2 * self.v[i] + (1.0 - B2) * grad[i] * grad[i];
            params[i] -= self.lr * (self.m[i] / c1) / ((self.v[i] / c2).sqrt() + 1e-8);
        }
    }
}

/// The vocabularies of a set of pairs.
pub fn vocabularies(pairs: &[Pair]) -> (Vocab, Vocab) {
    let words: Vec<String> = pairs.iter().flat_map(|p| tokens(&p.source)).collect();
    let symbols: Vec<&str> = pairs
        .iter()
        .flat_map(|p| p.target.iter().map(String::as_str))
        .collect();
    (
        Vocab::new(words.iter().map(String::as_str)),
        Vocab::new(symbols),
    )
}

/// Trains on `pairs` with the given vocabularies. `pretrained` gives a
/// word's vector (of `settings.embedding` values) where one exists; the
/// others start at random. `progress` hears (updates done, recent loss).
pub fn train(
    pairs: &[Pair],
    vocabularies: &(Vocab, Vocab),
    settings: &TrainSettings,
    pretrained: Option<&Pretrained>,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(usize, f64),
) -> Translator {
    let (source, target) = vocabularies.clone();
    let layout = Layout::new(Sizes {
        source_vocab: source.len(),
        target_vocab: target.len(),
        embedding: settings.embedding,
        hidden: settings.hidden,
    });
    let mut params = layout.init(rng);
    let mut pretrained_words = 0;
    if let Some(lookup) = pretrained {
        for (id, word) in source.words.iter().enumerate() {
            if let Some(v) = lookup(word).filter(|v| v.len() == settings.embedding) {
                let at = layout.source_embedding.offset + id * settings.embedding;
                params[at..at + settings.embedding].copy_from_slice(&v);
                pretrained_words += 1;
            }
        }
    }
    let encoded: Vec<(Vec<usize>, Vec<usize>)> = pairs
        .iter()
        .filter_map(|p| Some((source.source(&p.source), target.target(&p.target)?)))
        .collect();
    let max_len = encoded.iter().map(|(_, t)| t.len()).max().unwrap_or(1) + 1;
    let mut adam = Adam {
        m: vec![0.0; layout.total],
        v: vec![0.0; layout.total],
        t: 0,
        lr: settings.learning_rate,
    };
    let mut grad = vec![0.0; layout.total];
    let mut order: Vec<usize> = (0..encoded.len()).collect();
    let mut losses = Vec::new();
    let tenth = (settings.updates / 10).max(1);
    let mut recent = 0.0;
    for update in 0..settings.updates {
        if encoded.is_empty() || settings.interrupt.stop() {
            break;
        }
        let k = update % encoded.len();
        if k == 0 {
            order.shuffle(rng);
        }
        let (src, tgt) = &encoded[order[k]];
        let forced = rng.random::<f64>() < settings.teacher_forcing;
        let pass = forward(&params, &layout, src, tgt, &mut |_| forced);
        grad.iter_mut().for_each(|g| *g = 0.0);
        backward(&params, &layout, &pass, &mut grad);
        let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
        if norm > settings.clip_norm {
            let scale = settings.clip_norm / norm;
            grad.iter_mut().for_each(|g| *g *= scale);
        }
        adam.step(&mut params, &grad);
        recent += pass.loss;
        if (update + 1) % tenth == 0 {
            losses.push(recent / tenth as f64);
            progress(update + 1, recent / tenth as f64);
            recent = 0.0;
        }
    }
    Translator {
        source,
        target,
        layout,
        params,
        max_len,
        losses,
        pretrained_words,
    }
}

/// Whether the translation of `pair.source` is exactly its target.
pub fn exact(translator: &Translator, pair: &Pair) -> bool {
    translator.translate(&pair.source).0 == pair.target
}

/// One repeat of k-fold cross-validation: the pairs shuffled, cut into k
/// contiguous folds, a fresh model trained without each; the share of all
/// held-out pairs translated exactly.
pub fn cross_validate(
    pairs: &[Pair],
    folds: usize,
    settings: &TrainSettings,
    pretrained: Option<&Pretrained>,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(usize, usize),
) -> f64 {
    let vocab = vocabularies(pairs);
    let mut shuffled = pairs.to_vec();
    shuffled.shuffle(rng);
    let folds = folds.clamp(2, shuffled.len().max(2));
    let (mut correct, mut scored) = (0, 0);
    for f in 0..folds {
        let (lo, hi) = (f * shuffled.len() / folds, (f + 1) * shuffled.len() / folds);
        let training: Vec<Pair> = shuffled[..lo]
            .iter()
            .chain(&shuffled[hi..])
            .cloned()
            .collect();
        let model = train(&training, &vocab, settings, pretrained, rng, &mut |_, _| {});
        correct += shuffled[lo..hi].iter().filter(|p| exact(&model, p)).count();
        scored += hi - lo;
        progress(f + 1, folds);
        if settings.interrupt.stop() {
            break;
        }
    }
    // An interrupted run scores the folds it finished.
    correct as f64 / scored.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn pairs() -> Vec<Pair> {
        let p = |s: &str, t: &[&str]| Pair {
            source: s.into(),
            target: t.iter().map(|x| x.to_string()).collect(),
        };
        vec![
            p("go left at the end", &["0", "2000"]),
            p("take a left at the end", &["0", "2000"]),
            p("go right at the end", &["0", "1000"]),
            p("take a right at the end", &["0", "1000"]),
            p("go to the end", &["0"]),
            p("drive to the end", &["0"]),
            p("turn left", &["2000"]),
            p("turn right", &["1000"]),
        ]
    }

    #[test]
    fn a_small_model_learns_its_training_pairs() {
        let data = pairs();
        let settings = TrainSettings {
            embedding: 8,
            hidden: 16,
            updates: 1500,
            learning_rate: 0.01,
            teacher_forcing: 1.0,
            ..TrainSettings::default()
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let model = train(
            &data,
            &vocabularies(&data),
            &settings,
            None,
            &mut rng,
            &mut |_, _| {},
        );
        let right = data.iter().filter(|p| exact(&model, p)).count();
        assert_eq!(right, data.len(), "losses {:?}", model.losses);
        assert!(model.losses.last() < model.losses.first());
        let (symbols, attention) = model.translate("go left at the end");
        assert_eq!(attention.len(), symbols.len() + 1);
    }

    #[test]
    fn pretrained_vectors_are_used_where_given() {
        let data = pairs();
        let settings = TrainSettings {
            embedding: 4,
            hidden: 4,
            updates: 0,
            ..TrainSettings::default()
        };
        let lookup = |w: &str| (w == "left").then(|| vec![0.5; 4]);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let model = train(
            &data,
            &vocabularies(&data),
            &settings,
            Some(&lookup),
            &mut rng,
            &mut |_, _| {},
        );
        assert_eq!(model.pretrained_words, 1);
        let id = model.source.id("left").unwrap();
        let at = model.layout.source_embedding.offset + id * 4;
        assert_eq!(&model.params[at..at + 4], &[0.5; 4]);
    }
}
