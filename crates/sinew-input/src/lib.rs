//! Motion input for sinew: OpenSim's storage files (`.mot`, `.sto`), read as OpenSim and other
//! tools write them and written as OpenSim reads them; Azure Kinect body-tracking recordings in
//! the JSON of the Body Tracking SDK's `offline_processor` sample.

#![warn(missing_docs)]

pub mod kinect;
pub mod storage;

pub use kinect::{KinectError, KinectRecording, SkeletonFrame, KINECT_JOINTS};
pub use storage::{CoordinateMotion, Storage, StorageError};
