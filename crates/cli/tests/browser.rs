//! `lumen render -o view.html` in a real browser: headless Chromium opens the page from
//! `file://`, draws the first frame with WebGL, and its screenshot shows the surface with the
//! radius colours inside its silhouette; the console stays silent.
//!
//! Skips where Chromium is absent (`.ci/run` installs Debian's `chromium`);
//! `LUMEN_REQUIRE_BROWSER=1` makes that a failure. `LUMEN_CHROMIUM` names another binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use lumen_synth::{irregular_helix, HelixParams};

fn chromium() -> Option<PathBuf> {
    let named = std::env::var_os("LUMEN_CHROMIUM").map(PathBuf::from);
    let found = named.or_else(|| {
        ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"]
            .into_iter()
            .map(PathBuf::from)
            .find(|p| p.exists())
    });
    if found.is_none() {
        assert!(
            std::env::var_os("LUMEN_REQUIRE_BROWSER").is_none(),
            "LUMEN_REQUIRE_BROWSER is set and no Chromium was found"
        );
        eprintln!("skipped: no Chromium (apt-get install chromium, or set LUMEN_CHROMIUM)");
    }
    found
}

/// Headless, software WebGL, nothing reaching out to the network, a profile of its own.
fn browse(chromium: &Path, profile: &Path, args: &[&str], page: &Path) -> Output {
    Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1000,800",
            "--virtual-time-budget=10000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("running chromium")
}

/// RGB pixels of a PNG (Chromium writes RGB or RGBA).
fn pixels(path: &Path) -> (usize, usize, Vec<[u8; 3]>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let step = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("screenshot colour type {other:?}"),
    };
    let px = buf[..info.buffer_size()].chunks_exact(step).map(|c| [c[0], c[1], c[2]]).collect();
    (info.width as usize, info.height as usize, px)
}

#[test]
fn the_html_view_draws_the_surface_and_the_radius_colours_in_chromium() {
    let Some(chromium) = chromium() else { return };
    let dir = std::env::temp_dir().join(format!("lumen-browser-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = dir.join("helix.ply");
    let tube =
        irregular_helix(&HelixParams { triangles: 30_000, ..HelixParams::default() }).unwrap();
    lumen_io::write_mesh(&mesh, &tube.mesh).unwrap();
    let page = dir.join("view.html");
    let out = Command::new(env!("CARGO_BIN_EXE_lumen"))
        .args(["render", mesh.to_str().unwrap(), "-o", page.to_str().unwrap(), "-q"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    // The page after its scripts ran: a frame drawn, no error recorded.
    let dom = browse(&chromium, &dir.join("profile-dom"), &["--dump-dom"], &page);
    let html = String::from_utf8_lossy(&dom.stdout);
    let body = html.split("<body").nth(1).and_then(|b| b.split('>').next()).unwrap_or("");
    assert!(body.contains("data-errors=\"\""), "errors on the page: <body{body}>");
    let frames: usize = body
        .split("data-frames=\"")
        .nth(1)
        .and_then(|f| f.split('"').next())
        .and_then(|f| f.parse().ok())
        .unwrap_or(0);
    assert!(frames >= 1, "no frame drawn: <body{body}>");
    // The page writes nothing to the console when all is well. Software WebGL adds its own
    // performance notes (a stall when the compositor reads the canvas back): not errors.
    let stderr = String::from_utf8_lossy(&dom.stderr);
    let console: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") && !l.contains("GL Driver Message (OpenGL, Performance"))
        .collect();
    assert!(console.is_empty(), "console: {console:#?}");

    // A click on the line's middle point (`#pick`) reports its branch, arc length and radii.
    let pick = PathBuf::from(format!("{}#pick", page.display()));
    let dom = browse(&chromium, &dir.join("profile-pick"), &["--dump-dom"], &pick);
    let html = String::from_utf8_lossy(&dom.stdout);
    let picked = html.split("data-picked=\"").nth(1).and_then(|p| p.split('"').next());
    let picked =
        picked.unwrap_or_else(|| panic!("nothing picked: {}", &html[..html.len().min(400)]));
    for what in ["branch       0", "arc length", "radius", "section r."] {
        assert!(picked.contains(what), "{what} not in {picked}");
    }

    // The picture alone (`#bare` hides the panels).
    let shot = dir.join("view.png");
    let bare = PathBuf::from(format!("{}#bare", page.display()));
    let out = browse(
        &chromium,
        &dir.join("profile-shot"),
        &[&format!("--screenshot={}", shot.display())],
        &bare,
    );
    assert!(shot.exists(), "no screenshot: {}", String::from_utf8_lossy(&out.stderr));
    let (w, h, px) = pixels(&shot);
    let background = px[0];
    let differs = |p: [u8; 3]| p.iter().zip(background).any(|(&a, b)| a.abs_diff(b) > 12);
    let saturation = |p: [u8; 3]| p.iter().max().unwrap() - p.iter().min().unwrap();
    // The surface is a bluish grey (low saturation); viridis is saturated.
    let surface: Vec<usize> =
        (0..px.len()).filter(|&i| differs(px[i]) && saturation(px[i]) < 45).collect();
    let colour: Vec<usize> = (0..px.len()).filter(|&i| saturation(px[i]) > 80).collect();
    assert!(surface.len() > w * h / 50, "surface pixels: {} of {}", surface.len(), w * h);
    assert!(colour.len() > 300, "radius-coloured pixels: {}", colour.len());
    // Inside the silhouette: surface on both sides of each coloured pixel along its row.
    let is_surface = |x: usize, y: usize| differs(px[y * w + x]) && saturation(px[y * w + x]) < 45;
    let inside = colour
        .iter()
        .filter(|&&i| {
            let (x, y) = (i % w, i / w);
            let left = (x.saturating_sub(150)..x).any(|x| is_surface(x, y));
            let right = (x + 1..(x + 150).min(w)).any(|x| is_surface(x, y));
            left && right
        })
        .count();
    assert!(inside * 10 >= colour.len() * 9, "{inside} of {} coloured pixels inside", colour.len());
}
