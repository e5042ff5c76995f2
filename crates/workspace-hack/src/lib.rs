//! Holds no code. Every sinew crate depends on it so that every build of a subset of the
//! workspace (`cargo test --release` without the viewer, `cargo run -p sinew-cli`, maturin's
//! build of `sinew-py`, `cargo test -p sinew-viewer`) compiles each third-party crate with the
//! same features, and so reuses one build of it instead of compiling it again with other
//! features. Its `Cargo.toml` is written by `cargo hakari generate` from `.config/hakari.toml`
//! (which leaves bevy's, PyO3's and their async crates out: see there); `cargo hakari verify`
//! checks it is current.
