//! `duet completions` and `duet man`: the bash script loads in bash and
//! completes duet's subcommands and options, the zsh, fish and PowerShell
//! scripts name every subcommand, every page parses as roff naming each
//! option of its command, and `--version` works on every subcommand.

mod common;

use std::process::Command;

/// The subcommands `duet --help` lists (without clap's `help`).
fn subcommands() -> Vec<String> {
    let help = common::duet(&["--help"]);
    assert_eq!(help.code, 0, "{}", help.stderr);
    let listed: Vec<String> = help
        .stdout
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect();
    assert!(listed.len() >= 10, "{listed:?}");
    listed
}

/// The long options `duet SUBCOMMAND --help` lists.
fn long_options(sub: &str) -> Vec<String> {
    let help = common::duet(&[sub, "--help"]);
    assert_eq!(help.code, 0, "{}", help.stderr);
    let options: Vec<String> = help
        .stdout
        .split_whitespace()
        .filter(|w| w.starts_with("--") && w.len() > 2)
        .map(|w| w.trim_end_matches([',', '.', ')', '`']).to_string())
        .filter(|w| {
            w.chars()
                .skip(2)
                .all(|c| c.is_ascii_lowercase() || c == '-')
        })
        .collect();
    assert!(options.iter().any(|o| o == "--help"), "{sub}: {options:?}");
    options
}

/// What bash completes for the words `line` (the last one being completed),
/// with duet's completion script loaded.
fn bash_complete(script: &str, line: &[&str]) -> Vec<String> {
    let words = line
        .iter()
        .map(|w| format!("'{w}'"))
        .collect::<Vec<_>>()
        .join(" ");
    let program = format!(
        "{script}\n\
         complete -p duet || exit 9\n\
         COMP_WORDS=({words}); COMP_CWORD={cword}; COMP_LINE=\"${{COMP_WORDS[*]}}\"; COMP_POINT=${{#COMP_LINE}}\n\
         _duet duet \"${{COMP_WORDS[COMP_CWORD]}}\" \"${{COMP_WORDS[COMP_CWORD-1]}}\"\n\
         printf '%s\\n' \"${{COMPREPLY[@]}}\"\n",
        cword = line.len() - 1
    );
    let out = Command::new("bash")
        .args(["--norc", "--noprofile", "-c", &program])
        .output()
        .expect("run bash");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "bash exited {:?}: {stdout}{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let mut lines = stdout.lines();
    let registered = lines.next().unwrap_or("");
    assert!(
        registered.contains("complete") && registered.ends_with(" duet"),
        "`complete -p duet` printed {registered:?}"
    );
    lines.map(str::to_string).collect()
}

#[test]
fn the_bash_script_loads_and_completes_subcommands_and_options() {
    let script = common::duet(&["completions", "bash"]);
    assert_eq!(script.code, 0, "{}", script.stderr);
    let all = bash_complete(&script.stdout, &["duet", ""]);
    for sub in subcommands() {
        assert!(all.contains(&sub), "`duet <TAB>` lacks {sub}: {all:?}");
    }
    let r = bash_complete(&script.stdout, &["duet", "r"]);
    assert_eq!(r, ["run"], "`duet r<TAB>`");
    let options = bash_complete(&script.stdout, &["duet", "run", "--co"]);
    assert!(
        options.contains(&"--controller".to_string()),
        "`duet run --co<TAB>`: {options:?}"
    );
}

#[test]
fn zsh_fish_and_powershell_scripts_name_every_subcommand() {
    let subs = subcommands();
    // How each script offers a subcommand as a completion (not a word of
    // some description).
    type Offer = fn(&str) -> String;
    let offers: [(&str, Offer); 3] = [
        ("zsh", |sub| format!("'{sub}:")),
        ("fish", |sub| format!("-f -a \"{sub}\"")),
        ("powershell", |sub| {
            format!("[CompletionResult]::new('{sub}', '{sub}',")
        }),
    ];
    for (shell, offer) in offers {
        let script = common::duet(&["completions", shell]);
        assert_eq!(script.code, 0, "{shell}: {}", script.stderr);
        for sub in &subs {
            assert!(
                script.stdout.contains(&offer(sub)),
                "the {shell} script does not offer `{sub}`"
            );
        }
    }
    let bad = common::duet(&["completions", "tcsh"]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
}

/// The roff requests and escapes a page may hold: each line is text or a
/// request `.XX`, and every escape `\x` is one roff knows.
fn assert_roff(name: &str, roff: &str) {
    assert!(roff.starts_with(".ie") || roff.starts_with(".TH"), "{name}");
    assert!(roff.contains("\n.TH "), "{name} has no .TH");
    assert!(roff.contains(".SH NAME"), "{name} has no NAME section");
    assert!(roff.contains(".SH SYNOPSIS"), "{name} has no SYNOPSIS");
    for (i, line) in roff.lines().enumerate() {
        if let Some(request) = line.strip_prefix('.') {
            let word = request.split_whitespace().next().unwrap_or("");
            assert!(
                word.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '\\' || c == '"'),
                "{name}:{}: not a request: {line}",
                i + 1
            );
        }
        let mut chars = line.chars();
        while let Some(c) = chars.next() {
            if c == '\\' {
                let e = chars.next();
                assert!(
                    matches!(
                        e,
                        Some(
                            'f' | '-'
                                | '('
                                | '['
                                | '*'
                                | '&'
                                | '\\'
                                | 'e'
                                | '"'
                                | ' '
                                | '\''
                                | '|'
                                | '^'
                                | 'c'
                                | 'n'
                        )
                    ),
                    "{name}:{}: unknown escape \\{e:?} in {line}",
                    i + 1
                );
            }
        }
    }
}

/// The text `man` renders from roff, when man is installed: every option
/// of the page must show in it.
fn man_render(path: &std::path::Path) -> Option<String> {
    let out = Command::new("man")
        .arg("-l")
        .arg(path)
        .env("MANWIDTH", "100")
        .env("MAN_KEEP_FORMATTING", "0")
        .env("MANPAGER", "cat")
        .env("PAGER", "cat")
        .output()
        .ok()?;
    // Bold and underline come as overstrikes (`c\x08c`): keep the last
    // character of each.
    let text = String::from_utf8_lossy(&out.stdout);
    let mut plain = String::new();
    for c in text.chars() {
        if c == '\u{8}' {
            plain.pop();
        } else {
            plain.push(c);
        }
    }
    out.status
        .success()
        .then(|| plain.replace(['\u{2010}', '\u{2212}'], "-"))
}

#[test]
fn every_page_is_roff_with_each_option_of_its_command() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = common::duet(&["man", "--out", dir.path().to_str().expect("utf-8")]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let mut pages = vec![("duet.1".to_string(), None)];
    pages.extend(
        subcommands()
            .into_iter()
            .map(|s| (format!("duet-{s}.1"), Some(s))),
    );
    for (page, sub) in &pages {
        let path = dir.path().join(page);
        let roff = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{page}: {e}"));
        assert_roff(page, &roff);
        let options = match sub {
            Some(s) => long_options(s),
            None => vec!["--color".to_string(), "--version".to_string()],
        };
        let rendered = man_render(&path);
        for option in &options {
            // roff writes a hyphen as `\-`.
            let escaped = option.replace('-', "\\-");
            assert!(roff.contains(&escaped), "{page} lacks {option}");
            if let Some(text) = &rendered {
                assert!(
                    text.contains(option.as_str()),
                    "man -l {page} lacks {option}:\n{text}"
                );
            }
        }
    }
    // One page on standard output is the folder's page.
    let run = common::duet(&["man", "run"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let written = std::fs::read_to_string(dir.path().join("duet-run.1")).expect("duet-run.1");
    assert_eq!(run.stdout, written);
    let main = common::duet(&["man"]);
    assert!(main.stdout.contains(".SH SUBCOMMANDS"), "{}", main.stdout);
    let unknown = common::duet(&["man", "walk"]);
    assert_eq!(unknown.code, 2);
    assert!(
        unknown.stderr.contains("no subcommand `walk`"),
        "{}",
        unknown.stderr
    );
}

#[test]
fn every_subcommand_prints_the_version() {
    let version = format!("duet {}\n", env!("CARGO_PKG_VERSION"));
    let main = common::duet(&["--version"]);
    assert_eq!(main.stdout, version);
    for sub in subcommands() {
        let out = common::duet(&[&sub, "--version"]);
        assert_eq!(out.code, 0, "duet {sub} --version: {}", out.stderr);
        assert!(
            out.stdout
                .ends_with(&format!(" {}\n", env!("CARGO_PKG_VERSION"))),
            "duet {sub} --version printed {:?}",
            out.stdout
        );
    }
}
