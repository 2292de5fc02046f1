//! `cindy dialogue --kb kb [FILE]` — talk to the robot: reads human turns
//! (`H: …` lines) from FILE or stdin and prints the robot's replies
//! (`R: …`); `--trace` prints every stage; `--format json` for tools.

use super::fs::DiskLoader;
use super::output::{Format, print_diagnostics};
use super::{EXIT_ERRORS, EXIT_OK, EXIT_USAGE};
use crate::dialogue::beliefs::EngineBeliefs;
use crate::dialogue::{Dialogue, DialogueKb, TurnReport};
use crate::logic::Config;
use crate::nl::Sentence;
use crate::nl::discourse::NoMap;
use crate::nl::sem::Sem;
use crate::source::Sources;
use crate::syntax::kb::{LoadOptions, load};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

/// Arguments of `cindy dialogue`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The knowledge base: a directory (its robot.kb is the entry) or a file.
    #[arg(long, default_value = "kb")]
    kb: PathBuf,
    /// A file of turns (`H: …` lines; `R:` lines and `#` comments are
    /// skipped). Without it, turns are read from stdin.
    file: Option<PathBuf>,
    /// Print each stage's output: tokens, parse with guesses, surface
    /// semantics and modifiers, belief updates, new conclusions.
    #[arg(long)]
    trace: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
    /// Who the human is.
    #[arg(long, default_value = "cmdrX")]
    speaker: String,
    /// Conclusions below this confidence become questions (intentions to
    /// know) instead of beliefs [default: the KB's `adoption_threshold`,
    /// else 0.5].
    #[arg(long)]
    threshold: Option<f64>,
}

/// Runs the dialogue and returns the exit status.
pub fn run(args: Args) -> u8 {
    let entry = if args.kb.is_dir() {
        args.kb.join("robot.kb")
    } else {
        args.kb.clone()
    };
    if !entry.is_file() {
        eprintln!(
            "error: no knowledge base at {} (expected a directory with robot.kb, or a .kb file)",
            args.kb.display()
        );
        return EXIT_USAGE;
    }
    if let Some(t) = args.threshold
        && !(0.0..=1.0).contains(&t)
    {
        eprintln!("error: --threshold must be between 0 and 1, not {t}");
        return EXIT_USAGE;
    }
    let root = entry.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut sources = Sources::new();
    let (loaded, mut diagnostics) = load(
        &[entry],
        &DiskLoader,
        &mut sources,
        &LoadOptions::with_root(root),
    );
    let files: Vec<_> = loaded.files.iter().map(|f| &f.ast).collect();
    let (kb, more) = DialogueKb::from_files(&files);
    diagnostics.extend(more);
    let config = Config {
        threshold: args
            .threshold
            .or_else(|| EngineBeliefs::kb_threshold(&files))
            .unwrap_or(0.5),
        ..Config::default()
    };
    let (beliefs, more) = EngineBeliefs::from_files(&files, config);
    diagnostics.extend(more);
    crate::diag::sort(&mut diagnostics);
    if diagnostics.iter().any(|d| d.is_error()) {
        print_diagnostics(&diagnostics, &sources, args.format);
        return EXIT_ERRORS;
    }
    let Some(beliefs) = beliefs else {
        return EXIT_ERRORS;
    };
    let turns = match read_turns(args.file.as_deref()) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_USAGE;
        }
    };
    let places = NoMap;
    let mut dialogue = Dialogue::new(&kb, &places, beliefs);
    let speaker = Sem::sym(&args.speaker);
    let mut json = Vec::new();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for text in turns {
        let source = sources.add("<turn>", text.clone());
        let report = dialogue.hear(&speaker, &text, source);
        match args.format {
            Format::Json => json.push(turn_json(&text, &report)),
            Format::Human => {
                let printed = if args.trace {
                    format!("H: {text}\n{report}\n")
                } else {
                    report.replies.iter().map(|r| format!("R: {r}\n")).collect()
                };
                if out.write_all(printed.as_bytes()).is_err() {
                    return EXIT_OK;
                }
            }
        }
    }
    if args.format == Format::Json {
        let text = serde_json::to_string_pretty(&json).unwrap_or_else(|_| "[]".into());
        let _ = writeln!(out, "{text}");
    }
    EXIT_OK
}

/// The human turns of a transcript or of stdin.
fn read_turns(file: Option<&Path>) -> Result<Vec<String>, String> {
    let text = match file {
        Some(path) => std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?,
        None => {
            let mut s = String::new();
            for line in std::io::stdin().lock().lines() {
                let line = line.map_err(|e| format!("cannot read stdin: {e}"))?;
                s.push_str(&line);
                s.push('\n');
            }
            s
        }
    };
    Ok(turns_of(&text))
}

/// `H: text` lines (or plain lines) are turns; `R:` lines, `#` comments and
/// blank lines are skipped, so a scenario transcript can be replayed.
pub fn turns_of(text: &str) -> Vec<String> {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#') && !l.starts_with("R:"))
        .map(|l| l.strip_prefix("H:").unwrap_or(l).trim().to_string())
        .collect()
}

fn turn_json(text: &str, report: &TurnReport) -> serde_json::Value {
    let sentences: Vec<serde_json::Value> = report
        .heard
        .sentences
        .iter()
        .map(|s| match s {
            Sentence::Understood(u) => serde_json::json!({
                "utterance": u.to_string(),
                "parse": u.derivation,
                "guesses": u.guesses.iter().map(ToString::to_string).collect::<Vec<_>>(),
                "surface": u.surface.to_string(),
                "modifiers": u.modifiers.iter().map(ToString::to_string).collect::<Vec<_>>(),
                "references": u.resolutions.iter().map(ToString::to_string).collect::<Vec<_>>(),
            }),
            Sentence::NotUnderstood {
                text,
                unusable,
                reason,
            } => serde_json::json!({
                "not_understood": text, "unusable": unusable, "reason": reason,
            }),
        })
        .collect();
    serde_json::json!({
        "human": text,
        "tokens": report.heard.tokens.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "sentences": sentences,
        "updates": report.sentences.iter().flat_map(|s| s.updates.iter().map(ToString::to_string)).collect::<Vec<_>>(),
        "beliefs": report.sentences.iter().flat_map(|s| s.changes.iter().map(ToString::to_string)).collect::<Vec<_>>(),
        "questions": report.questions.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "replies": report.replies,
    })
}
