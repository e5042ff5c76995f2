//! Motion input for sinew. So far: OpenSim's storage files (`.mot`, `.sto`), read as OpenSim
//! and other tools write them and written as OpenSim reads them.

#![warn(missing_docs)]

pub mod storage;

pub use storage::{CoordinateMotion, Storage, StorageError};
