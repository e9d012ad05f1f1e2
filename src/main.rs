//! `bppt`: the command-line front end over the planning core (see [`cli`]). Native only:
//! on `wasm32` (where `wasm-pack test` still builds the binary) it is an empty program, so
//! the wasm build pulls no command-line dependencies.

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
