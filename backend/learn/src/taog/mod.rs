//! The tactile-glove paper's unsupervised temporal And-Or graphs (Liu et
//! al., "Unsupervised learning of hierarchical models for hand-object
//! interactions"): segmenting and labelling glove streams without
//! supervision and inducing a grammar over the labels.
//!
//! - [`ward`]: Ward's agglomerative clustering of frames (kodama), cut to k.
//! - [`dtak`]: the Dynamic Time Alignment Kernel between two frame sequences.
//! - [`aca`]: Aligned Cluster Analysis — kernel k-means over segments with
//!   the DTAK, the segmentation by dynamic programming (eqs. 2–3).
//! - [`events`]: segments of all demonstrations compared by DTAK and
//!   clustered by kernel k-means, so labels agree across demonstrations.
//! - [`induce`]: T-AOG induction after Tu et al. (2013): And-Or fragments
//!   from biclusters of adjacent pairs while they raise the posterior.
//! - [`infer`]: labels refined under a grammar by Gibbs sampling with
//!   simulated annealing over p(Γ | A) · p(A | G) (§IV).
//! - [`pipeline`]: the steps above in order over a set of demonstrations.
//! - [`jaog`]: Tu et al.'s learner's corpus and grammar formats (the
//!   OpenBottle data), read, written, and turned into SCFGs.

pub mod aca;
pub mod dtak;
pub mod events;
pub mod induce;
pub mod infer;
pub mod jaog;
pub mod pipeline;
pub mod ward;

#[cfg(test)]
mod openbottle_tests;
