//! `ossa`: with a subcommand (or `--help`, `--version`) it runs the command line (crate
//! `ossa-cli`, clap); otherwise it opens the editor (crate `ossa-editor`, behind the default
//! feature `editor`): `ossa` on the built-in humanoid, `ossa FILE` on FILE.

use std::io::Write;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let first = args.first().map(String::as_str);
    if first
        .is_some_and(|a| ossa_cli::SUBCOMMANDS.contains(&a) || ossa_cli::INFO_FLAGS.contains(&a))
    {
        command_line(&args);
    } else {
        run_editor(&args);
    }
}

/// Parses `args` with clap and runs the subcommand; `ossa lab` opens the editor.
fn command_line(args: &[String]) {
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    // Output is collected first so that a failure never leaves a partial JSON document.
    let mut out = Vec::new();
    let result = match ossa_cli::parse(args) {
        Ok(ossa_cli::Parsed::Run(cli)) => match cli.command {
            ossa_cli::Command::Lab(lab) => return run_lab(&lab),
            command => command.run(&mut input, &mut out),
        },
        Ok(ossa_cli::Parsed::Print(text)) => {
            out = text.into_bytes();
            Ok(())
        }
        Err(e) => Err(e),
    };
    if let Err(e) = result {
        eprintln!("ossa: {e}");
        std::process::exit(e.exit_code());
    }
    if let Err(e) = std::io::stdout().write_all(&out) {
        eprintln!("ossa: cannot write output: {e}");
        std::process::exit(1);
    }
}

/// Without the editor (built with `--no-default-features`), only the subcommands run.
#[cfg(not(feature = "editor"))]
fn run_editor(_args: &[String]) {
    no_editor();
}

/// Without the editor, `ossa lab` cannot open.
#[cfg(not(feature = "editor"))]
fn run_lab(_lab: &ossa_cli::lab::LabArgs) {
    no_editor();
}

/// Says that this build has no editor, and exits with status 2.
#[cfg(not(feature = "editor"))]
fn no_editor() -> ! {
    eprintln!(
        "ossa: this build has no editor; run a subcommand ({}; see ossa --help)",
        ossa_cli::SUBCOMMANDS.join(", ")
    );
    std::process::exit(2);
}

/// The editor branch: `ossa` opens the built-in humanoid, `ossa FILE` opens FILE.
#[cfg(feature = "editor")]
fn run_editor(args: &[String]) {
    let open = match args {
        [] => None,
        [flag] if flag.starts_with('-') => {
            eprintln!("ossa: unknown option '{flag}' (try ossa --help)");
            std::process::exit(2);
        }
        [file] => Some(file.clone()),
        _ => {
            eprintln!("ossa: the editor opens one file at a time (try ossa --help)");
            std::process::exit(2);
        }
    };
    if let Err(e) = ossa_editor::run(open) {
        eprintln!("ossa: cannot start the editor: {e}");
        std::process::exit(1);
    }
}

/// `ossa lab [FILE] [--lesson NAME|FILE]`: the editor with the rotation lab open (on
/// `builtin:gimbal` unless FILE is given).
#[cfg(feature = "editor")]
fn run_lab(lab: &ossa_cli::lab::LabArgs) {
    let mut config = ossa_editor::AppConfig::for_desktop(None);
    config.lab = true;
    config.lesson = lab.lesson.clone();
    config.open = Some(lab.file_or_default());
    if let Err(e) = ossa_editor::run_with(config) {
        eprintln!("ossa: cannot start the editor: {e}");
        std::process::exit(1);
    }
}
