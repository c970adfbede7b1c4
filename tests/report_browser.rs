//! The shipped report (`reports/shipped/bulker60k/index.html`) in a real browser: headless Chromium
//! (Debian's `chromium`, which `.ci/run` installs when missing) loads a copy of the page with a
//! small probe script that scrolls through the whole page, and the test checks that the page
//! raises no script errors, that every figure renders (inline SVG with a size, every `<img>`
//! loaded and decoded), that no table is wider than the text column or the window and the page
//! no wider than the window, that the verdict is in the first screen (1280 × 900 window), and
//! that every relative link of the page exists. Screenshots of the first screen and of the whole
//! page are left in the test's scratch folder for a person to look at. Where no Chromium is
//! found, the test says so and checks the links only.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Window of the check [px]: a laptop screen.
const WINDOW: (u32, u32) = (1280, 900);

fn report() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("reports/shipped/bulker60k")
}

/// The Chromium binary: `AIRLUBE_CHROMIUM`, else Debian's `/usr/bin/chromium`.
fn chromium() -> Option<PathBuf> {
    let p = std::env::var_os("AIRLUBE_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    p.is_file().then_some(p)
}

/// Flags of a headless run on a machine without a display or network (the background
/// networking flags keep Chromium from calling out at start).
fn flags(profile: &Path) -> Vec<String> {
    let mut f: Vec<String> = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
    ]
    .map(String::from)
    .to_vec();
    f.push(format!("--user-data-dir={}", profile.display()));
    f.push(format!("--window-size={},{}", WINDOW.0, WINDOW.1));
    f
}

/// Copies the report folder's regular files (not sub-folders) into `dst`.
fn copy_report(dst: &Path) {
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(report()).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, dst.join(p.file_name().unwrap())).unwrap();
        }
    }
}

/// The probe: collects script errors from the first moment; after `load` it scrolls through the
/// whole page, screen by screen (so lazily loaded content loads and every figure is reached),
/// waits for every image to settle, and writes what it found into `data-check` on `<body>`:
/// figures, figures without a size, images, images that did not decode, the verdict's bottom,
/// the window height, script errors, tables wider than the page's text column or than the
/// window, the page's width beyond the window, and the page's height.
const PROBE: &str = r#"<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push(String(e.message || e.type)), true);
window.addEventListener('load', () => {
  const v = [...document.querySelectorAll('p')].find(p => p.textContent.startsWith('Verdict:'));
  const verdictBottom = v ? Math.round(v.getBoundingClientRect().bottom) : -1;
  const pageHeight = document.documentElement.scrollHeight;
  let y = 0;
  const step = () => {
    window.scrollTo(0, y);
    y += window.innerHeight;
    if (y < pageHeight + window.innerHeight) { setTimeout(step, 50); return; }
    const imgs = [...document.images];
    Promise.all(imgs.map(i => i.decode().catch(() => null))).then(() => {
      const svgs = [...document.querySelectorAll('svg')];
      const badSvg = svgs.filter(s => { const r = s.getBoundingClientRect(); return !(r.width > 0 && r.height > 0); }).length;
      const badImg = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).length;
      const column = document.body.clientWidth;
      const wide = [...document.querySelectorAll('table')].filter(t =>
        t.getBoundingClientRect().width > column + 1 || t.scrollWidth > t.clientWidth + 1 ||
        t.getBoundingClientRect().right > window.innerWidth).length;
      const overflow = Math.max(0, document.documentElement.scrollWidth - window.innerWidth);
      document.body.setAttribute('data-check', [svgs.length, badSvg, imgs.length, badImg,
        verdictBottom, window.innerHeight, window.__errors.length, wide, overflow,
        pageHeight].join(' '));
    });
  };
  step();
});
</script>"#;

/// Every relative `href`/`src` of the page names a file or folder of the report.
fn check_links(html: &str) -> usize {
    let mut n = 0;
    for attr in ["href=\"", "src=\""] {
        for part in html.split(attr).skip(1) {
            let target = part.split('"').next().unwrap_or_default();
            if target.contains("://") || target.starts_with('#') || target.is_empty() {
                continue;
            }
            let path = target.split('#').next().unwrap_or_default();
            assert!(
                report().join(path).exists(),
                "index.html links to {target}, which the report does not have"
            );
            n += 1;
        }
    }
    n
}

#[test]
fn the_report_loads_in_chromium_with_the_verdict_on_the_first_screen() {
    let html = std::fs::read_to_string(report().join("index.html")).unwrap();
    let links = check_links(&html);
    eprintln!("{links} relative links resolved");
    let Some(browser) = chromium() else {
        // In CI (CI=true) .ci/run installs Chromium: its absence there is a failure, not a skip.
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but no Chromium at /usr/bin/chromium (nor AIRLUBE_CHROMIUM): the browser \
             test must run in CI"
        );
        eprintln!(
            "browser test cannot run: no Chromium at /usr/bin/chromium (set AIRLUBE_CHROMIUM, or \
             install Debian's chromium as .ci/run does); links checked only"
        );
        return;
    };
    let dir =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("browser-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_report(&dir);
    assert!(html.contains("<head>"), "index.html has a <head>");
    std::fs::write(
        dir.join("probe.html"),
        html.replacen("<head>", &format!("<head>{PROBE}"), 1),
    )
    .unwrap();
    let url = |name: &str| format!("file://{}", dir.join(name).display());
    let out = Command::new(&browser)
        .args(flags(&dir.join("profile")))
        .args(["--virtual-time-budget=10000", "--dump-dom"])
        .arg(url("probe.html"))
        .output()
        .expect("start chromium");
    assert!(
        out.status.success(),
        "chromium --dump-dom: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    let check = dom
        .split("data-check=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap_or_else(|| panic!("the probe did not run: no data-check in the DOM"));
    let v: Vec<i64> = check.split(' ').map(|x| x.parse().unwrap()).collect();
    let [svgs, bad_svg, imgs, bad_img, verdict_bottom, height, errors, wide, overflow, page] =
        v[..]
    else {
        panic!("probe result {check:?}")
    };
    eprintln!(
        "{svgs} SVG figures, {imgs} images over a {page} px page; verdict ends at {verdict_bottom} of {height} px"
    );
    assert_eq!(errors, 0, "script errors on the page");
    assert!(svgs >= 10, "the report's figures are inline SVG: {svgs}");
    assert!(page > height, "the whole page was read: {page} px");
    assert_eq!(bad_svg, 0, "figures without a rendered size");
    assert_eq!(bad_img, 0, "images that did not load or decode");
    assert_eq!(
        wide, 0,
        "tables wider than the page's text column or the window"
    );
    assert_eq!(
        overflow, 0,
        "the page is {overflow} px wider than the window"
    );
    assert!(
        verdict_bottom > 0 && verdict_bottom <= height,
        "the verdict must be on the first screen: bottom {verdict_bottom} px of {height}"
    );
    // Screenshots of the first screen and of the whole page (a window as tall as the page).
    for (name, size) in [
        ("first_screen.png", WINDOW),
        ("whole_page.png", (WINDOW.0, page.clamp(1, 16_384) as u32)),
    ] {
        let shot = dir.join(name);
        let mut f = flags(&dir.join("profile"));
        f.retain(|a| !a.starts_with("--window-size="));
        f.push(format!("--window-size={},{}", size.0, size.1));
        let out = Command::new(&browser)
            .args(f)
            .arg(format!("--screenshot={}", shot.display()))
            .arg(url("index.html"))
            .output()
            .expect("start chromium");
        assert!(out.status.success(), "chromium --screenshot");
        let png = std::fs::read(&shot).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "a PNG screenshot");
        eprintln!("screenshot: {}", shot.display());
    }
}
