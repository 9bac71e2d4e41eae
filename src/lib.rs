//! fender: reconstruction of low-speed bumper-to-bumper crashes from the quasi-static
//! force-deformation curve of the bumper system (SAE 2012-01-0598, Scott et al.).
//!
//! This is the `fender` command. Its modules are private: the command line is its surface,
//! run as the `fender` binary runs it ([`run_args`]) or in memory for a host program such as the
//! Python package ([`run_in_memory`]: cases given as text, outputs handed back as bytes). The
//! models, readers and reports live in the `fender-*` crates of the workspace.
//!
//! ```
//! // `fender --version` is answered by the parser, which hands its text back.
//! match fender::run_args(["fender", "--version"]) {
//!     Err(fender::Failure::Usage(e)) => assert!(e.to_string().starts_with("fender ")),
//!     _ => panic!("--version is answered by the parser"),
//! }
//! ```

mod builtin;
mod cli;
mod console;
mod output;

pub use cli::{run_args, run_in_memory, Failure};
pub use output::{MemoryFiles, MEMORY_ROOT};
