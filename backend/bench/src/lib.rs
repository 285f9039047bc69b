//! The papers' central tables reproduced on the simulators and the real
//! OpenBottle corpus, behind `taskstudio bench …` (the CLI lives in the
//! server; the work lives here, on the learners and the data alone):
//!
//! - [`aog`]: the AoG paper's evaluation on simulated cloth folding
//!   (Figure 5, Table 1);
//! - [`correct`]: dialogue-style correction with a simulated teacher;
//! - [`boxes`]: the SCFG paper's box-handling study (Table IV, EM);
//! - [`glove`]: Table I of the tactile-glove paper on the glove simulator;
//! - [`openbottle`]: T-AOG induction on OpenBottle beside jAOG's grammar;
//! - [`flag`]: the logic-words paper's flag task (Fig. 4, the OR choice);
//! - [`bell`]: its bell task (Fig. 13, Table 2); [`pca`]: the PCA plots of
//!   its memory cells (Figs. 6–9);
//! - [`symbols`]: the learned-symbols paper's skills, symbols and change
//!   points on the corridor simulator; [`grounding`]: its translation to
//!   symbols and planning in unseen maps.
//!
//! `benches/` holds the speed benches that compare the parsers and ACA/DTAK
//! with their Python peers (`make bench`).

pub mod aog;
pub mod bell;
pub mod boxes;
pub mod correct;
pub mod flag;
pub mod glove;
pub mod grounding;
pub mod openbottle;
pub mod pca;
pub mod symbols;
