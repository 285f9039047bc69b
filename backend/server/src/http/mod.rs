//! The HTTP layer every route shares: the error type and its problem+json
//! answers ([`error`]), the extractors for JSON, queries, `If-Match` and the
//! actor ([`extract`]), whole lists read through pages ([`listing`]), work
//! moved off the async workers ([`blocking`]), and the Host/Origin guard
//! with its security headers ([`boundary`]).

pub mod blocking;
pub mod boundary;
pub mod error;
pub mod extract;
pub mod listing;
