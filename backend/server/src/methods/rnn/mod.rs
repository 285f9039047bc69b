//! Logic words to robot motion (the logic-words paper, Yamada et al. 2017):
//! an LSTM that turns instructions like "red and blue up true" into arm
//! motion for the flag and bell tasks. The learner is `taskstudio_learn::rnn`,
//! the tasks `taskstudio_datasets::logic_words`.
//!
//! So far the method has its command line ([`cli`]: `taskstudio rnn
//! situations` and `taskstudio rnn forward`); its training job, model kind,
//! robot page and 3D views come next (issue 18).

pub mod cli;
