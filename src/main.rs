//! The `fender` command line: a thin shell over the library.

fn main() {
    if let Err(failure) = fender::run_args(std::env::args_os()) {
        std::process::exit(failure.report());
    }
}
