//! The `fender` command line: a thin shell over the library.

fn main() {
    match fender::run_args(std::env::args_os()) {
        Ok(()) => {}
        Err(fender::Failure::Usage(e)) => e.exit(),
        Err(fender::Failure::Command(e)) => {
            eprintln!("fender: error: {e}");
            std::process::exit(2);
        }
        Err(fender::Failure::CasesFailed(n)) => {
            eprintln!("fender: {n} case(s) failed; each is a row of the summary with its error");
            std::process::exit(1);
        }
    }
}
