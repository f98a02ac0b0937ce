//! The memory a run will need, estimated before the work from the output's size, against
//! `--max-memory` (by default half the physical memory), so that a run too large for the machine
//! is refused with the figure instead of being killed, or aborting, half-way.
//!
//! The bytes a pixel costs were measured: the peak resident size (`/usr/bin/time -v`) of
//! `xbsc render --width W` from W = 2048 to 4096 grows by 20 to 21 bytes a pixel in flat mode
//! on the examples and on 1,000 small strokes, 28 with a canvas-wide stroke under them (the
//! buffers at their largest add up to 32);
//! of `xbsc diffuse` on constraint images of 2048 x 2048 and 4096 x 4096 (RGB) by 65 bytes a
//! pixel on one thread, and 19 more for each further thread solving a channel of its own
//! (only up to [`xbsc_diffuse::SIDE_BY_SIDE_MAX_PIXELS`]); of `xbsc render` in diffuse mode
//! by 13 bytes a picture pixel more than that. The constants round up. See
//! `docs/FORMAT.md`, "Limits".

use super::CliError;

/// Bytes a pixel of the output costs a flat or outline render at its peak: the picture (16),
/// the pixels' states (1), the recorded blends (at most 5), and the largest stroke's mesh
/// attributes (9) and coverage (1) where that stroke covers the whole picture.
pub const FLAT_BYTES_PER_PIXEL: u64 = 32;
/// Bytes a pixel of the picture costs a diffuse render besides the solve (the coverage and
/// edge rasters, the composed image and the PNG encoder's copy).
pub const DIFFUSE_PICTURE_BYTES_PER_PIXEL: u64 = 16;
/// Bytes a pixel of the solved domain costs, on one thread, whatever the channels: the
/// multigrid hierarchy (17), one channel's vectors (19), the fixed-pixel flags and claims (5),
/// rounded up; [`SOLVE_BYTES_PER_CHANNEL`] more per channel.
pub const SOLVE_BYTES_PER_PIXEL: u64 = 46;
/// Bytes a pixel of the solved domain costs per colour channel: its value in the constraints
/// and in the solution.
pub const SOLVE_BYTES_PER_CHANNEL: u64 = 8;
/// Bytes a pixel of the solved domain costs for each thread beyond the first that solves a
/// channel of its own, with vectors and a solution of its own.
pub const SOLVE_BYTES_PER_THREAD: u64 = 20;
/// Bytes a pixel of the solved domain costs for each channel's solution kept beyond those of
/// the threads ([`xbsc_diffuse::solutions_kept`]).
pub const SOLVE_BYTES_PER_KEPT_SOLUTION: u64 = 4;

/// Bytes a pixel of a solved domain of `pixels` pixels costs a solve of `channels` channels on
/// `threads` threads: no more threads solve a channel of their own than there are channels,
/// and none beyond the first on a domain larger than
/// [`xbsc_diffuse::SIDE_BY_SIDE_MAX_PIXELS`] ([`xbsc_diffuse::channels_side_by_side`]), where
/// the solutions of the channels are not kept together either.
pub fn solve_bytes_per_pixel(pixels: u64, channels: usize, threads: usize) -> u64 {
    let working = xbsc_diffuse::channels_side_by_side(pixels, channels, threads) as u64;
    let kept = xbsc_diffuse::solutions_kept(pixels, channels) as u64;
    SOLVE_BYTES_PER_PIXEL
        + SOLVE_BYTES_PER_CHANNEL * channels as u64
        + SOLVE_BYTES_PER_THREAD * (working - 1)
        + SOLVE_BYTES_PER_KEPT_SOLUTION * kept.saturating_sub(working)
}
/// What a run needs besides its pixels: the program, the scene, the geometry.
pub const BASE_BYTES: u64 = 64 << 20;
/// The allowance when the physical memory cannot be read (not Linux).
pub const FALLBACK_LIMIT: u64 = 4 << 30;

/// `--max-memory`, shared by the subcommands that render.
#[derive(clap::Args, Clone, Debug)]
pub struct MemoryArgs {
    /// The most memory the run may use, such as 2G, 512M or 1000000000 (bytes) [default:
    /// half the physical memory]. A run estimated to need more is refused before it starts.
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
}

impl MemoryArgs {
    /// Refuses a run of `pixels` output pixels at `bytes_per_pixel` (`what` says what it is,
    /// such as "a 8192x8192 flat render") whose painted regions cost `union` more, when it
    /// exceeds the allowance.
    pub fn check(
        &self,
        what: &str,
        pixels: u64,
        bytes_per_pixel: u64,
        union: Option<&SelfCrossings>,
    ) -> Result<(), CliError> {
        self.check_with_union(
            what,
            estimate(pixels, bytes_per_pixel),
            format!("{bytes_per_pixel} bytes a pixel"),
            union,
            "render smaller",
        )
    }

    /// [`MemoryArgs::check_bytes`] with the cost of `union`, the most self-crossing stroke's
    /// painted-region union, added to `needed` and named in the message.
    pub fn check_with_union(
        &self,
        what: &str,
        needed: u64,
        how: String,
        union: Option<&SelfCrossings>,
        instead: &str,
    ) -> Result<(), CliError> {
        match union {
            None => self.check_bytes(what, needed, &how, instead),
            Some(union) => self.check_bytes(
                what,
                needed.saturating_add(union.bytes()),
                &format!("{how}, and {}", union.describe()),
                &format!(
                    "{instead}, or give stroke \"{}\" fewer crossings",
                    xbsc::scene::echo(union.stroke)
                ),
            ),
        }
    }

    /// Refuses a run estimated at `needed` bytes (`how` says how the figure was made, `instead`
    /// what else the user can do) when it exceeds the allowance.
    pub fn check_bytes(
        &self,
        what: &str,
        needed: u64,
        how: &str,
        instead: &str,
    ) -> Result<(), CliError> {
        let (limit, source) = match &self.max_memory {
            Some(text) => (parse_size(text)?, "--max-memory"),
            None => default_limit(),
        };
        if needed <= limit {
            return Ok(());
        }
        Err(CliError::new(format!(
            "{what} needs about {} ({how}), more than the {} allowed by {source}; \
             give --max-memory {} to allow it, or {instead}",
            show_bytes(needed),
            show_bytes(limit),
            round_up_size(needed)
        )))
    }

    /// Refuses a diffuse render of `picture` pixels whose solve covers a domain of `domain`
    /// pixels (the picture grown to cover the strokes) of `channels` channels on `threads`
    /// threads, when it exceeds the allowance.
    pub fn check_diffuse(
        &self,
        what: &str,
        picture: u64,
        domain: u64,
        channels: usize,
        threads: usize,
        union: Option<&SelfCrossings>,
    ) -> Result<(), CliError> {
        let solve = solve_bytes_per_pixel(domain, channels, threads);
        let needed = estimate(picture, DIFFUSE_PICTURE_BYTES_PER_PIXEL)
            .saturating_add(domain.saturating_mul(solve));
        let how = if domain == picture {
            format!("{} bytes a pixel", DIFFUSE_PICTURE_BYTES_PER_PIXEL + solve)
        } else {
            format!(
                "{DIFFUSE_PICTURE_BYTES_PER_PIXEL} bytes a picture pixel, {solve} a pixel of the \
                 {domain}-pixel domain solved"
            )
        };
        self.check_with_union(what, needed, how, union, "render smaller")
    }
}

/// The estimated peak of a run of `pixels` at `bytes_per_pixel`.
pub fn estimate(pixels: u64, bytes_per_pixel: u64) -> u64 {
    BASE_BYTES.saturating_add(pixels.saturating_mul(bytes_per_pixel))
}

/// Bytes a control point of the scene costs a deformation at its peak (the scene as read, the
/// plan's copy, the deformed copy and the geometry of the stroke being solved). Measured: the
/// peak resident size of `xbsc deform --all` on the random scenes of 10,000 and 30,000
/// five-point strokes grows by 1.45 KB a control point.
pub const DEFORM_BYTES_PER_POINT: u64 = 1536;
/// Bytes the painted-region union of the stroke being solved costs besides its self-crossings:
/// its tessellation is capped (`xbsc::tessellation::MAX_SAMPLES` samples a curve), and the
/// largest measured, a 10,000-point stroke with radii of 5,000 px at a 0.01 px tolerance
/// (341,000 mesh vertices), peaked at 54 MB.
pub const DEFORM_STROKE_BYTES: u64 = 96 << 20;
/// Bytes a self-crossing of a stroke's control polygon
/// ([`xbsc::region::control_polygon_crossings`]) costs the painted-region union: measured
/// 1.02 KB on stars of 300, 600 and 1,000 points (44,000 to 500,000 crossings, 50 to 508 MB),
/// of degree 1 and 3, 4 and 40 px wide, in `xbsc deform`; `xbsc geometry` and a flat
/// `xbsc render` of the 3,000-point star (4.5 million crossings) peaked at 4.5 GB.
pub const UNION_BYTES_PER_CROSSING: u64 = 1100;

/// The stroke whose control polygon crosses itself most among those whose painted region a
/// run computes, and how many times: the term of the union's memory that grows with the square
/// of the control points. Every subcommand that computes painted regions (`deform`, `animate`,
/// `render`, `export`, `geometry`) counts it so.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SelfCrossings<'a> {
    pub stroke: &'a str,
    pub count: u64,
}

impl<'a> SelfCrossings<'a> {
    /// The most self-crossing of `strokes`; `None` when none crosses itself.
    pub fn worst(strokes: impl IntoIterator<Item = &'a xbsc::Stroke>) -> Option<SelfCrossings<'a>> {
        strokes
            .into_iter()
            .map(|s| SelfCrossings {
                stroke: s.id.as_str(),
                count: xbsc::region::control_polygon_crossings(s),
            })
            .filter(|c| c.count > 0)
            .max_by_key(|c| c.count)
    }

    /// What the crossings cost the union, bytes.
    pub fn bytes(&self) -> u64 {
        self.count.saturating_mul(UNION_BYTES_PER_CROSSING)
    }

    pub fn describe(&self) -> String {
        format!(
            "stroke \"{}\" whose control polygon crosses itself {} times, at {UNION_BYTES_PER_CROSSING} bytes a crossing in the painted region's union",
            xbsc::scene::echo(self.stroke),
            self.count
        )
    }
}

/// The estimated peak of a run that holds a scene of `points` control points and the geometry
/// of one stroke at a time, besides the painted-region union's crossings ([`SelfCrossings`]):
/// `xbsc deform` (the scene, the plan's copy, the deformed copy) and `xbsc geometry` (the scene
/// and its listing).
pub fn scene_estimate(points: u64) -> u64 {
    BASE_BYTES
        .saturating_add(points.saturating_mul(DEFORM_BYTES_PER_POINT))
        .saturating_add(DEFORM_STROKE_BYTES)
}

/// Half the physical memory (`MemTotal` of `/proc/meminfo`), or [`FALLBACK_LIMIT`] where it
/// cannot be read, with where the figure comes from.
fn default_limit() -> (u64, &'static str) {
    match physical_memory() {
        Some(total) => (total / 2, "default (half the physical memory)"),
        None => (
            FALLBACK_LIMIT,
            "default (4 GiB: the physical memory is unknown)",
        ),
    }
}

fn physical_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    parse_meminfo(&text)
}

/// `MemTotal:  16314312 kB` in bytes.
fn parse_meminfo(text: &str) -> Option<u64> {
    let line = text.lines().find(|line| line.starts_with("MemTotal:"))?;
    let kilobytes: u64 = line
        .trim_start_matches("MemTotal:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    kilobytes.checked_mul(1024)
}

/// `2G`, `512M`, `64K` (powers of 1024, `B`/`iB` suffixes allowed) or a number of bytes.
pub fn parse_size(text: &str) -> Result<u64, CliError> {
    let bad = || {
        CliError::new(format!(
            "--max-memory takes a size such as 2G, 512M or a number of bytes, got \"{text}\""
        ))
    };
    let trimmed = text.trim();
    let upper = trimmed.to_ascii_uppercase();
    let without = upper
        .strip_suffix("IB")
        .or_else(|| upper.strip_suffix('B'))
        .unwrap_or(&upper);
    let (digits, unit) = match without.char_indices().last() {
        Some((i, 'K')) => (&without[..i], 1u64 << 10),
        Some((i, 'M')) => (&without[..i], 1 << 20),
        Some((i, 'G')) => (&without[..i], 1 << 30),
        Some((i, 'T')) => (&without[..i], 1 << 40),
        _ => (without, 1),
    };
    let value: f64 = digits.trim().parse().map_err(|_| bad())?;
    if !(value.is_finite() && value > 0.0) {
        return Err(bad());
    }
    let bytes = value * unit as f64;
    if bytes >= u64::MAX as f64 {
        return Err(bad());
    }
    Ok(bytes as u64)
}

/// `1.4 GiB`, `300 MiB`.
fn show_bytes(bytes: u64) -> String {
    let gib = bytes as f64 / f64::from(1u32 << 30);
    if gib >= 1.0 {
        format!("{gib:.1} GiB")
    } else {
        format!("{:.0} MiB", bytes as f64 / f64::from(1u32 << 20))
    }
}

/// A `--max-memory` value at or above `bytes`: whole GiB, or whole MiB below one GiB.
fn round_up_size(bytes: u64) -> String {
    let gib = 1u64 << 30;
    if bytes >= gib {
        format!("{}G", bytes.div_ceil(gib))
    } else {
        format!("{}M", bytes.div_ceil(1 << 20))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_in_powers_of_1024() {
        assert_eq!(parse_size("2G").unwrap(), 2 << 30);
        assert_eq!(parse_size("512m").unwrap(), 512 << 20);
        assert_eq!(parse_size("1.5GiB").unwrap(), 3 << 29);
        assert_eq!(parse_size("64KB").unwrap(), 64 << 10);
        assert_eq!(parse_size("1000").unwrap(), 1000);
        for bad in ["", "G", "-1G", "0", "lots", "1e30T"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn physical_memory_reads_from_meminfo() {
        let text = "MemTotal:       16314312 kB\nMemFree:  1 kB\n";
        assert_eq!(parse_meminfo(text), Some(16_314_312 * 1024));
        assert_eq!(parse_meminfo("nothing"), None);
    }

    #[test]
    fn a_run_over_the_allowance_is_refused_with_the_figure_and_the_option() {
        let args = MemoryArgs {
            max_memory: Some("1G".to_owned()),
        };
        let pixels = 8192 * 8192;
        // 16 + 46 + 3 * 8 = 86 bytes a pixel on one thread: 5.4 GiB with the 64 MiB base.
        let error = args
            .check_diffuse("a 8192x8192 diffuse render", pixels, pixels, 3, 1, None)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("needs about 5.4 GiB (86 bytes a pixel)"),
            "{error}"
        );
        assert!(
            error.contains("the 1.0 GiB allowed by --max-memory"),
            "{error}"
        );
        assert!(error.contains("--max-memory 6G"), "{error}");
        assert!(args
            .check_diffuse("a small render", 100 * 100, 100 * 100, 4, 4, None)
            .is_ok());
    }

    #[test]
    fn the_estimate_counts_the_grown_domain_and_the_threads() {
        let small = xbsc_diffuse::SIDE_BY_SIDE_MAX_PIXELS;
        // Every channel's solution kept: two more than the thread's own.
        assert_eq!(solve_bytes_per_pixel(small, 3, 1), 78);
        // A thread per channel at most.
        assert_eq!(solve_bytes_per_pixel(small, 3, 2), 94);
        assert_eq!(solve_bytes_per_pixel(small, 3, 16), 110);
        assert_eq!(solve_bytes_per_pixel(small, 4, 16), 138);
        // Beyond (about 1448 x 1448), one channel at a time on all threads.
        assert_eq!(solve_bytes_per_pixel(small + 1, 3, 2), 70);
        assert_eq!(solve_bytes_per_pixel(2048 * 2048, 3, 2), 70);
        assert_eq!(solve_bytes_per_pixel(8192 * 8192, 4, 16), 78);
        let args = MemoryArgs {
            max_memory: Some("1G".to_owned()),
        };
        // 1000 x 1000 pictures: fine alone, refused once the domain is 16 times larger.
        let picture = 1000 * 1000;
        assert!(args
            .check_diffuse("a render", picture, picture, 3, 1, None)
            .is_ok());
        let error = args
            .check_diffuse("a render", picture, 16 * picture, 3, 1, None)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("70 a pixel of the 16000000-pixel domain solved"),
            "{error}"
        );
    }

    #[test]
    fn a_deformation_is_estimated_from_its_points_and_self_crossings() {
        let base = BASE_BYTES + DEFORM_STROKE_BYTES;
        assert_eq!(scene_estimate(0), base);
        assert_eq!(scene_estimate(10), base + 10 * DEFORM_BYTES_PER_POINT);
        assert_eq!(scene_estimate(u64::MAX), u64::MAX);
        let args = MemoryArgs {
            max_memory: Some("1G".to_owned()),
        };
        // A star of 3,000 points crosses itself about 4.5 million times: about 4.8 GiB.
        let star = SelfCrossings {
            stroke: "s",
            count: 4_500_000,
        };
        assert_eq!(star.bytes(), 4_500_000 * UNION_BYTES_PER_CROSSING);
        let error = args
            .check_with_union(
                "deforming stroke \"s\"",
                scene_estimate(3000),
                "3000 control points".to_owned(),
                Some(&star),
                "deform fewer strokes",
            )
            .unwrap_err()
            .to_string();
        assert!(error.contains("needs about 4.8 GiB"), "{error}");
        assert!(
            error.contains("stroke \"s\" whose control polygon crosses itself 4500000 times"),
            "{error}"
        );
        assert!(error.contains("--max-memory 5G"), "{error}");
        // The same crossings cost a render as much, on top of its pixels.
        let error = args
            .check(
                "a 100x100 flat render",
                100 * 100,
                FLAT_BYTES_PER_PIXEL,
                Some(&star),
            )
            .unwrap_err()
            .to_string();
        assert!(
            error.contains(&format!(
                "needs about 4.7 GiB ({FLAT_BYTES_PER_PIXEL} bytes a pixel, and stroke"
            )),
            "{error}"
        );
        assert!(args
            .check(
                "a 100x100 flat render",
                100 * 100,
                FLAT_BYTES_PER_PIXEL,
                None
            )
            .is_ok());
    }

    #[test]
    fn the_worst_self_crossing_stroke_is_found() {
        let scene = xbsc::Scene::from_json_str(
            r##"{"format":"xbsc","version":1,"canvas":{"width":10,"height":10},"strokes":[
            {"id":"line","degree":1,"points":[{"x":0,"y":0,"r":[1,1],"color":["#000000","#000000"]},{"x":5,"y":5,"r":[1,1],"color":["#000000","#000000"]}]},
            {"id":"bow","degree":1,"points":[{"x":0,"y":0,"r":[1,1],"color":["#000000","#000000"]},{"x":10,"y":10,"r":[1,1],"color":["#000000","#000000"]},{"x":10,"y":0,"r":[1,1],"color":["#000000","#000000"]},{"x":0,"y":10,"r":[1,1],"color":["#000000","#000000"]}]}]}"##,
        )
        .unwrap();
        assert_eq!(
            SelfCrossings::worst(&scene.strokes),
            Some(SelfCrossings {
                stroke: "bow",
                count: 1
            })
        );
        assert_eq!(SelfCrossings::worst(&scene.strokes[..1]), None);
    }
}
