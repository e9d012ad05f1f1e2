//! `bppt`: the command-line front end over the planning core (see [`cli`]).

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
