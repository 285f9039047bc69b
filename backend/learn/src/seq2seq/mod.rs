//! Sequence-to-sequence translation with attention, the learned-symbols
//! paper's mapping from instructions to symbol sequences (Gopalan et al.
//! 2020, §III-B): [`vocab`] (the tokeniser and vocabularies), [`model`]
//! (GRU encoder, Bahdanau attention, GRU decoder; forward, backward,
//! greedy decoding) and [`train`] (Adam, cross-validated exact match).

pub mod model;
pub mod train;
pub mod vocab;

pub use train::{
    Pair, Pretrained, TrainSettings, Translator, cross_validate, exact, train, vocabularies,
};
pub use vocab::{Vocab, tokens};
