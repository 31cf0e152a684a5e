//! `ossa`: with a subcommand it runs headless (crate `ossa-cli`); otherwise it opens the editor
//! (crate `ossa-editor`, behind the default feature `editor`).

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args
        .first()
        .is_some_and(|a| ossa_cli::SUBCOMMANDS.contains(&a.as_str()))
    {
        let stdin = std::io::stdin();
        let mut input = stdin.lock();
        // Output is collected first so that a failure never leaves a partial JSON document.
        let mut out = Vec::new();
        let result = ossa_cli::run(&args, &mut input, &mut out);
        use std::io::Write;
        let flushed = result
            .is_ok()
            .then(|| std::io::stdout().write_all(&out))
            .transpose();
        match (result, flushed) {
            (Ok(()), Ok(_)) => {}
            (Err(e), _) => {
                eprintln!("ossa: {e}");
                std::process::exit(e.exit_code());
            }
            (Ok(()), Err(e)) => {
                eprintln!("ossa: cannot write output: {e}");
                std::process::exit(1);
            }
        }
    } else {
        run_editor(&args);
    }
}

/// Without the editor (built with `--no-default-features`), only the subcommands run.
#[cfg(not(feature = "editor"))]
fn run_editor(_args: &[String]) {
    eprintln!(
        "ossa: this build has no editor; run a subcommand ({})",
        ossa_cli::SUBCOMMANDS.join(", ")
    );
    std::process::exit(2);
}

/// The editor branch: `ossa` opens the built-in humanoid, `ossa FILE` opens FILE, `ossa lab
/// [FILE] [--lesson NAME]` opens the rotation lab (on `builtin:gimbal` unless FILE is given).
#[cfg(feature = "editor")]
fn run_editor(args: &[String]) {
    if args.first().is_some_and(|a| a == "lab") {
        run_lab(&args[1..]);
        return;
    }
    let open = match args {
        [] => None,
        [flag] if flag == "--help" || flag == "-h" => {
            println!("usage: ossa [FILE | builtin:NAME]    open the editor");
            println!("       ossa lab [FILE] [--lesson NAME|FILE]    open the rotation lab");
            println!(
                "       ossa <{}> ...    run headless (see docs/cli.md)",
                ossa_cli::SUBCOMMANDS.join("|")
            );
            return;
        }
        [flag] if flag.starts_with('-') => {
            eprintln!("ossa: unknown option '{flag}' (try --help)");
            std::process::exit(2);
        }
        [file] => Some(file.clone()),
        _ => {
            eprintln!("ossa: the editor opens one file at a time (try --help)");
            std::process::exit(2);
        }
    };
    if let Err(e) = ossa_editor::run(open) {
        eprintln!("ossa: cannot start the editor: {e}");
        std::process::exit(1);
    }
}

/// `ossa lab [FILE] [--lesson NAME|FILE]`: the editor with the rotation lab open.
#[cfg(feature = "editor")]
fn run_lab(args: &[String]) {
    let mut config = ossa_editor::AppConfig::for_desktop(None);
    config.lab = true;
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match arg.as_str() {
            "--lesson" => match rest.next() {
                Some(name) => config.lesson = Some(name.clone()),
                None => {
                    eprintln!(
                        "ossa lab: --lesson needs a lesson name or file (built in: gimbal-lock)"
                    );
                    std::process::exit(2);
                }
            },
            flag if flag.starts_with('-') => {
                eprintln!("ossa lab: unknown option '{flag}' (try ossa --help)");
                std::process::exit(2);
            }
            file if config.open.is_none() => config.open = Some(file.to_string()),
            _ => {
                eprintln!("ossa lab: opens one file at a time (try ossa --help)");
                std::process::exit(2);
            }
        }
    }
    config
        .open
        .get_or_insert_with(|| "builtin:gimbal".to_string());
    if let Err(e) = ossa_editor::run_with(config) {
        eprintln!("ossa: cannot start the editor: {e}");
        std::process::exit(1);
    }
}
