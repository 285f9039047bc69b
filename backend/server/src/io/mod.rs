//! Data in and out of the studio that is not one method's: project bundles
//! ([`bundle`], and the imports of other tools' datasets), exports in other
//! tools' formats ([`export`]), the sample projects loaded on first start
//! ([`sample`]), what ffprobe reads from media and the peaks and thumbnails
//! derived from it ([`media_probe`]), Rerun recordings through their own
//! writer ([`recording`]), transcript files into utterances and
//! tiers ([`transcript_import`]), and the sweeps of scratch files and
//! unreferenced blobs ([`housekeeping`]).

pub mod bundle;
pub mod export;
pub mod housekeeping;
pub mod media_probe;
pub mod recording;
pub mod sample;
pub mod transcript_import;
