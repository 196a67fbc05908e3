//! Reading input files within bounds: only regular files, each kind with a
//! size limit, and references from a design file confined to its directory.

pub mod output;
pub mod read;
pub mod reference;
