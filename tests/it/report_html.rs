//! The HTML report (`cindy run|execute|plan --html`): snapshots of the
//! page's data part, and a headless Chromium that renders the page and is
//! checked through its DOM (rooms, chat lines, one bar per executed action,
//! the robot moving with the time), with a screenshot kept under
//! `target/report-html/` for people to look at.
use crate::common::cindy;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Where the pages and screenshots of these tests go (kept after the run).
fn artifacts() -> PathBuf {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
        .join("report-html");
    std::fs::create_dir_all(&dir).expect("the artifact directory");
    dir
}

/// Runs `cindy` with `args` plus `--html OUT` and returns the page.
fn page_of(args: &[&str], name: &str) -> (PathBuf, String) {
    let out = artifacts().join(format!("{name}.html"));
    let out_s = out.display().to_string();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--html", &out_s]);
    let (code, stdout, stderr) = cindy(&all);
    assert_eq!(code, 0, "{stderr}\n{stdout}");
    let page = std::fs::read_to_string(&out).expect("the page was written");
    (out, page)
}

fn data(page: &str) -> Value {
    cindy::report::data_of(page).expect("the page embeds its data as JSON")
}

fn run_s2() -> (PathBuf, String) {
    page_of(&["run", "domains/usar/scenarios/s2.scenario"], "s2")
}

#[test]
fn the_run_page_is_self_contained_and_its_data_is_the_run() {
    let (_, page) = run_s2();
    // Nothing is fetched: the only address is the SVG namespace's name.
    let rest = page.replace("http://www.w3.org/2000/svg", "");
    for remote in [
        "http:", "https:", "src=", "<link", "url(", "fetch(", "import",
    ] {
        assert!(!rest.contains(remote), "the page must not load `{remote}`");
    }
    let d = data(&page);
    insta::assert_json_snapshot!("s2_run_data", d);
    // The same run's JSON transcript: one bar per executed action, one chat
    // line per line said, in the same order.
    let (code, json, _) = cindy(&[
        "run",
        "domains/usar/scenarios/s2.scenario",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let t: Value = serde_json::from_str(&json).unwrap();
    let entries = t["entries"].as_array().unwrap();
    let of_kind = |k: &str| entries.iter().filter(|e| e["kind"] == k).count();
    assert_eq!(d["actions"].as_array().unwrap().len(), of_kind("action"));
    assert_eq!(
        d["chat"].as_array().unwrap().len(),
        of_kind("human") + of_kind("robot")
    );
    assert_eq!(d["plans"].as_array().unwrap().len(), of_kind("plan"));
    for a in d["actions"].as_array().unwrap() {
        assert!(a["start"].as_f64() <= a["end"].as_f64(), "{a}");
    }
}

#[test]
fn the_page_is_the_same_on_every_run() {
    let (_, a) = page_of(&["run", "domains/usar/scenarios/s3.scenario"], "s3-a");
    let (_, b) = page_of(&["run", "domains/usar/scenarios/s3.scenario"], "s3-b");
    assert_eq!(a, b);
}

#[test]
fn faults_and_hidden_truth_are_kept_apart_from_what_the_robot_knew() {
    let (_, page) = page_of(
        &["run", "domains/usar/scenarios/s2-door-blocked.scenario"],
        "s2-door-blocked",
    );
    let d = data(&page);
    let map = &d["map"];
    assert!(!map["blocked"].as_array().unwrap().is_empty(), "{map}");
    assert!(!d["faults"].as_array().unwrap().is_empty());
    let item = &map["items"][0];
    assert_eq!(item["places"][0]["place"], "at");
    // What the robot knew never names the true room of an item before it
    // sensed it: knowledge comes from the transcript only.
    let sources: Vec<&str> = d["knowledge"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k["source"].as_str().unwrap())
        .collect();
    assert!(sources.contains(&"belief") && sources.contains(&"sensed"));
    let failed: Vec<&Value> = d["actions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|a| a["ok"] == false)
        .collect();
    assert!(!failed.is_empty(), "the blocked door makes a move fail");
}

#[test]
fn goal_outcomes_carry_the_reason_of_every_skip() {
    let (_, page) = page_of(
        &["run", "domains/usar/scenarios/s3-deadline.scenario"],
        "s3-deadline",
    );
    let d = data(&page);
    for g in d["goals"].as_array().unwrap() {
        if ["skipped", "failed", "replaced", "withdrawn"].contains(&g["status"].as_str().unwrap()) {
            assert!(g["reason"].is_string(), "{g}");
        }
    }
}

#[test]
fn the_execute_page_has_the_rounds_and_actions_of_the_timeline() {
    let (_, page) = page_of(
        &[
            "execute",
            "domains/usar/domain.pddl",
            "domains/usar/problems/s1.pddl",
            "--observations",
            "tests/fixtures/execute/s1--blocked.obs",
        ],
        "execute-s1-blocked",
    );
    let d = data(&page);
    insta::assert_json_snapshot!("execute_s1_blocked_data", d);
    assert_eq!(d["kind"], "execute");
    assert!(d["plans"].as_array().unwrap().len() >= 2, "a replan");
}

#[test]
fn the_plan_page_shows_concurrency_and_the_makespan() {
    let Some(ipc) =
        crate::common::ipc_benchmarks("the_plan_page_shows_concurrency_and_the_makespan")
    else {
        return;
    };
    let dir = ipc.join("temporal/matchcellar-2011");
    let (domain, problem) = (dir.join("domain.pddl"), dir.join("p01.pddl"));
    let (d_s, p_s) = (domain.display().to_string(), problem.display().to_string());
    let (_, page) = page_of(&["plan", &d_s, &p_s], "plan-matchcellar-p01");
    let d = data(&page);
    assert_eq!(d["kind"], "plan");
    // Matchcellar needs a match lit while a fuse is mended.
    assert!(d["concurrency"].as_u64().unwrap() >= 2, "{d}");
    let makespan = d["makespan"].as_f64().unwrap();
    let steps = d["plans"][0]["steps"].as_array().unwrap();
    let last = steps
        .iter()
        .map(|s| s["start"].as_f64().unwrap() + s["duration"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((last - makespan).abs() < 1e-6, "{last} vs {makespan}");
    let mut redacted = d.clone();
    redacted["title"] = Value::from("matchcellar p01");
    insta::assert_json_snapshot!("plan_matchcellar_p01_data", redacted);
}

// ---- the browser -------------------------------------------------------

/// Debian's Chromium, if installed. Under CI it must be (`.ci/run`
/// installs it).
fn chromium() -> Option<PathBuf> {
    let found = [
        std::env::var_os("CHROMIUM").map(PathBuf::from),
        Some(PathBuf::from("/usr/bin/chromium")),
        Some(PathBuf::from("/usr/bin/chromium-browser")),
    ]
    .into_iter()
    .flatten()
    .find(|p| p.exists());
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but Chromium is missing: .ci/run installs it with apt-get"
        );
        eprintln!(
            "skipped: no Chromium (apt-get install chromium, or set CHROMIUM) to render the report"
        );
    }
    found
}

/// Runs Chromium on `url`; one browser at a time, so the render times the
/// tests check are not those of browsers competing for the cores.
fn headless(browser: &Path, extra: &[String], url: &str) -> (String, f64) {
    static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    static RUNS: AtomicUsize = AtomicUsize::new(0);
    let run = RUNS.fetch_add(1, Ordering::Relaxed);
    let profile = artifacts().join(format!("profile-{}-{run}", std::process::id()));
    let started = Instant::now();
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=3000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("chromium runs");
    let seconds = started.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&profile);
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (String::from_utf8_lossy(&out.stdout).into_owned(), seconds)
}

fn dump(browser: &Path, page: &Path, fragment: &str) -> String {
    let url = format!("file://{}{fragment}", page.display());
    headless(browser, &["--dump-dom".to_string()], &url).0
}

fn screenshot(browser: &Path, page: &Path, fragment: &str, name: &str, size: &str) -> PathBuf {
    let shot = artifacts().join(format!("{name}.png"));
    let url = format!("file://{}{fragment}", page.display());
    headless(
        browser,
        &[
            format!("--screenshot={}", shot.display()),
            format!("--window-size={size}"),
        ],
        &url,
    );
    assert!(shot.exists(), "no screenshot at {}", shot.display());
    eprintln!("screenshot: {}", shot.display());
    shot
}

fn attr(dom: &str, element: &str, name: &str) -> Option<String> {
    let at = dom.find(element)?;
    let tag_end = at + dom[at..].find('>')?;
    let tag = &dom[at..tag_end];
    let key = format!(" {name}=\"");
    let from = tag.find(&key)? + key.len();
    let len = tag[from..].find('"')?;
    Some(tag[from..from + len].to_string())
}

fn count(dom: &str, needle: &str) -> usize {
    dom.matches(needle).count()
}

#[test]
fn chromium_renders_the_run_and_the_slider_moves_the_robot() {
    let Some(browser) = chromium() else { return };
    let (path, page) = run_s2();
    let d = data(&page);
    let start = dump(&browser, &path, "#t=0");
    for l in d["map"]["locations"].as_array().unwrap() {
        let label = format!("class=\"room-label\">{}<", l["name"].as_str().unwrap());
        assert!(start.contains(&label), "no label {label}");
    }
    assert_eq!(
        count(&start, "class=\"chat-line"),
        d["chat"].as_array().unwrap().len()
    );
    assert_eq!(
        count(&start, "class=\"action-bar"),
        d["actions"].as_array().unwrap().len()
    );
    assert!(count(&start, "class=\"goal-row\"") >= 1);
    // During the first move and at the end, the robot is somewhere else.
    let first_move = d["actions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["command"].as_str().unwrap().starts_with("(move"))
        .expect("s2 moves");
    let mid = (first_move["start"].as_f64().unwrap() + first_move["end"].as_f64().unwrap()) / 2.0;
    let during = dump(&browser, &path, &format!("#t={mid}"));
    let end = dump(&browser, &path, &format!("#t={}", d["end"]));
    let at = |dom: &str| {
        (
            attr(dom, "id=\"robot\"", "cx").unwrap(),
            attr(dom, "id=\"robot\"", "cy").unwrap(),
        )
    };
    assert_ne!(at(&start), at(&during));
    assert_ne!(at(&during), at(&end));
    assert_ne!(at(&start), at(&end));
    assert!(start.contains(" future\""), "later lines are dimmed at t=0");
    assert!(!end.contains(" future\""), "every line is said by the end");
    let ms: f64 = attr(&start, "<body", "data-render-ms")
        .expect("the page times its rendering")
        .parse()
        .unwrap();
    assert!(ms < 1000.0, "rendering took {ms} ms");
    screenshot(&browser, &path, "#t=0", "s2-start", "1500,1300");
    screenshot(
        &browser,
        &path,
        &format!("#t={mid}&truth"),
        "s2-moving-truth",
        "1500,1300",
    );
}

#[test]
fn chromium_renders_the_plan_gantt_chart() {
    let Some(browser) = chromium() else { return };
    let Some(ipc) = crate::common::ipc_benchmarks("chromium_renders_the_plan_gantt_chart") else {
        return;
    };
    let dir = ipc.join("temporal/matchcellar-2011");
    let (d_s, p_s) = (
        dir.join("domain.pddl").display().to_string(),
        dir.join("p01.pddl").display().to_string(),
    );
    let (path, page) = page_of(&["plan", &d_s, &p_s], "plan-matchcellar-p01-dom");
    let d = data(&page);
    let dom = dump(&browser, &path, "");
    assert_eq!(
        count(&dom, "class=\"plan-bar"),
        d["plans"][0]["steps"].as_array().unwrap().len()
    );
    assert!(dom.contains("class=\"makespan\""));
    screenshot(&browser, &path, "", "plan-matchcellar-p01", "1300,700");
}

/// The largest shipped scenario's page is under 1 MB and Chromium renders
/// it in under a second (the page's own performance.now() mark).
#[test]
fn the_largest_scenario_page_is_small_and_fast() {
    let mut largest: Option<(usize, PathBuf, String)> = None;
    for scenario in crate::common::cases::files("domains/usar/scenarios", "scenario") {
        let name = scenario.file_stem().unwrap().to_string_lossy().into_owned();
        let s = scenario.display().to_string();
        let (path, page) = page_of(&["run", &s], &format!("size-{name}"));
        eprintln!("{name}: {} bytes", page.len());
        if largest.as_ref().is_none_or(|(n, _, _)| page.len() > *n) {
            largest = Some((page.len(), path, name));
        }
    }
    let (bytes, path, name) = largest.unwrap();
    assert!(bytes < 1 << 20, "{name}: {bytes} bytes");
    let Some(browser) = chromium() else { return };
    let url = format!("file://{}", path.display());
    let (dom, seconds) = headless(&browser, &["--dump-dom".to_string()], &url);
    let ms: f64 = attr(&dom, "<body", "data-render-ms")
        .unwrap()
        .parse()
        .unwrap();
    eprintln!(
        "largest: {name}, {bytes} bytes, rendered in {ms} ms; the headless dump took {seconds:.2} s"
    );
    assert!(ms < 1000.0, "{name} rendered in {ms} ms");
}
