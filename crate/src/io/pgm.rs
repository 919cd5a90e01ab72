//! ROS `map_server` maps: a PGM image plus a YAML file saying how to read it.
//!
//! The YAML keys are those of ROS `map_server` (and nav2's `map_server`): `image`, `resolution`,
//! `origin: [x, y, yaw]`, `occupied_thresh`, `free_thresh`, `negate` and `mode`
//! (`trinary` | `scale` | `raw`). Each pixel `x` of an image with maximum value `maxval` becomes an
//! occupancy `p = (maxval − x) / maxval` (black = 1, white = 0), or `x / maxval` with `negate`; then
//! `p > occupied_thresh` is an obstacle, `p < free_thresh` is free, and anything in between is
//! *unknown*. In `raw` mode the pixel value itself is the occupancy in percent (0–100; above 100,
//! such as 255 = −1, is unknown) and is compared with the same thresholds.
//!
//! The result is a binary [`OccupancyGrid`], so cells that are unknown (and, in `scale` mode, the
//! graded cells between the thresholds that ROS would keep as partial costs) are **treated as
//! obstacles**: a planner never routes through space nobody has seen. [`RosMap::unknown_cells`]
//! says how many there were.
//!
//! Image rows run from the top of the map, as grid rows do, and `origin` is the world position of
//! the lower-left pixel, as [`GridFrame::origin`] is, so no flip is needed. ROS notes that much of
//! its stack ignores `yaw`; so does this module (it is reported in [`MapYaml::origin_yaw_rad`]).
//!
//! The PGM reader takes binary (`P5`) and plain (`P2`) images with 8-bit samples (`maxval` ≤ 255)
//! and `#` comments (Netpbm, "pgm — Netpbm grayscale image format"). The YAML reader is a small
//! hand-written one for these flat files: `key: value` lines, `#` comments, quoted strings, flow
//! `[a, b, c]` or block `- a` lists for `origin`. Unknown keys are ignored, as ROS does.

use crate::geom::Point;
use crate::grid::{GridFrame, OccupancyGrid};
use crate::limits::{Limits, RESOLUTION_M};
use serde::{Deserialize, Serialize};

/// What is wrong with a PGM image or its YAML file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PgmError {
    /// The image is not a readable 8-bit PGM.
    #[error("PGM image: {0}")]
    Image(String),
    /// The YAML file is malformed or has an unusable value.
    #[error("map YAML line {line}: {message}")]
    Yaml {
        /// 1-based line number (0 when the problem is a missing key).
        line: usize,
        /// What is wrong and how to fix it.
        message: String,
    },
}

fn image_err(message: impl Into<String>) -> PgmError {
    PgmError::Image(message.into())
}

fn yaml_err(line: usize, message: impl Into<String>) -> PgmError {
    PgmError::Yaml { line, message: message.into() }
}

/// A decoded grayscale image.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PgmImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The largest sample value (white), 1–255.
    pub maxval: u8,
    /// Row-major samples from the top-left pixel.
    pub pixels: Vec<u8>,
}

/// How pixel values become occupancy (ROS `map_server`'s `mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapMode {
    /// Occupied, free or unknown by the two thresholds (the ROS default).
    #[default]
    Trinary,
    /// As trinary, but ROS keeps values between the thresholds as graded costs; here they are
    /// obstacles like unknown cells.
    Scale,
    /// The pixel value is the occupancy in percent.
    Raw,
}

/// The contents of a ROS map YAML file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapYaml {
    /// The image file name, as written (resolved by the caller, relative to the YAML file).
    pub image: String,
    /// Cell size.
    ///
    /// # Units
    /// Metres per cell.
    pub resolution_m: f64,
    /// World position of the lower-left pixel (default 0, 0).
    ///
    /// # Units
    /// Metres.
    pub origin: Point,
    /// The map's yaw from `origin`; ignored by this module, as by much of ROS.
    ///
    /// # Units
    /// Radians.
    pub origin_yaw_rad: f64,
    /// Occupancy above which a pixel is an obstacle (default 0.65).
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free (default 0.196).
    pub free_thresh: f64,
    /// Whether white means occupied (default false).
    pub negate: bool,
    /// How values are read (default trinary).
    pub mode: MapMode,
}

/// A ROS map read into the planner's types.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMap {
    /// Obstacles (occupied and unknown cells) and free cells.
    pub grid: OccupancyGrid,
    /// Where the grid sits in the world.
    pub frame: GridFrame,
    /// How many cells were unknown (or graded, in scale mode) and became obstacles.
    pub unknown_cells: usize,
}

/// Reads a PGM image (`P5` binary or `P2` plain, 8-bit, with `#` comments) within the default
/// [`Limits`].
///
/// The size is checked against the limits and against the bytes actually present before the pixel
/// buffer is allocated.
///
/// ```
/// let img = amrplan::io::pgm::parse_pgm(b"P2\n# two by one\n2 1\n255\n0 255\n").unwrap();
/// assert_eq!((img.width, img.height, img.pixels.clone()), (2, 1, vec![0, 255]));
/// ```
pub fn parse_pgm(bytes: &[u8]) -> Result<PgmImage, PgmError> {
    parse_pgm_with(bytes, &Limits::default())
}

/// Reads a PGM image within `limits` (file length and map size).
pub fn parse_pgm_with(bytes: &[u8], limits: &Limits) -> Result<PgmImage, PgmError> {
    limits.check_input("PGM image", bytes.len()).map_err(|e| image_err(e.to_string()))?;
    let mut pos = 0usize;
    let magic = bytes.get(..2).ok_or_else(|| image_err("the file is empty or too short to be a PGM image"))?;
    let plain = match magic {
        b"P5" => false,
        b"P2" => true,
        b"P1" | b"P4" => return Err(image_err("this is a PBM (black-and-white) image; save it as PGM (grayscale)")),
        b"P3" | b"P6" => return Err(image_err("this is a PPM (colour) image; save it as PGM (grayscale)")),
        _ => {
            return Err(image_err(
                "it does not start with 'P5' or 'P2'; is it a PGM image? (PNG maps must be converted to PGM)",
            ));
        }
    };
    pos += 2;
    let mut header = [0u64; 3];
    for (slot, what) in header.iter_mut().zip(["width", "height", "maxval"]) {
        *slot = header_number(bytes, &mut pos, what)?;
    }
    let [width, height, maxval] = header;
    limits.check_size(width, height).map_err(|e| image_err(e.to_string()))?;
    if maxval == 0 || maxval > 255 {
        return Err(image_err(format!(
            "maxval {maxval}: only 8-bit images (maxval 1–255) are read; save the map as an 8-bit PGM"
        )));
    }
    let n = (width * height) as usize;
    let pixels = if plain {
        // Every sample needs at least one digit and one separator: refuse before allocating.
        if bytes.len().saturating_sub(pos) < n.saturating_mul(2).saturating_sub(1) {
            return Err(image_err(format!(
                "the image is truncated: {width}×{height} samples cannot fit in the {} bytes left",
                bytes.len() - pos
            )));
        }
        let mut pixels = Vec::with_capacity(n);
        for i in 0..n {
            let v = next_number(bytes, &mut pos).ok_or_else(|| {
                image_err(format!(
                    "the image is truncated or damaged: sample {} of {n} is missing or not a number",
                    i + 1
                ))
            })?;
            if v > maxval {
                return Err(image_err(format!("sample {} is {v}, above the maxval {maxval}", i + 1)));
            }
            pixels.push(v as u8);
        }
        pixels
    } else {
        // Exactly one whitespace byte separates maxval from the raster.
        match bytes.get(pos) {
            Some(b) if b.is_ascii_whitespace() => pos += 1,
            _ => return Err(image_err("the header must end with one whitespace byte before the pixels")),
        }
        let raster = &bytes[pos..];
        if raster.len() < n {
            return Err(image_err(format!(
                "the image is truncated: {width}×{height} needs {n} pixel bytes, the file has {}",
                raster.len()
            )));
        }
        if let Some(i) = raster[..n].iter().position(|&v| v as u64 > maxval) {
            return Err(image_err(format!("pixel {} is {}, above the maxval {maxval}", i + 1, raster[i])));
        }
        raster[..n].to_vec()
    };
    Ok(PgmImage { width: width as u32, height: height as u32, maxval: maxval as u8, pixels })
}

/// Reads the header field `what` at `pos` (after whitespace and comments): a whole number of at
/// most 10 digits, with a message that says what is wrong with anything else.
fn header_number(bytes: &[u8], pos: &mut usize, what: &str) -> Result<u64, PgmError> {
    let before = *pos;
    if let Some(v) = next_number(bytes, pos) {
        return Ok(v);
    }
    // Not a number: say why, quoting the token (up to whitespace, at most 24 bytes).
    *pos = before;
    skip_blanks(bytes, pos);
    let rest = &bytes[(*pos).min(bytes.len())..];
    let token: Vec<u8> = rest.iter().copied().take_while(|b| !b.is_ascii_whitespace() && *b != b'#').take(24).collect();
    let shown = String::from_utf8_lossy(&token);
    let digits = token.iter().take_while(|b| b.is_ascii_digit()).count();
    Err(image_err(if token.is_empty() {
        format!("the header ended before the {what}")
    } else if token[0] == b'-' {
        format!("the {what} '{shown}' is negative; it must be a whole number of pixels")
    } else if digits == token.len() {
        format!("the {what} '{shown}' has more than 10 digits; no map is that large")
    } else {
        format!("the {what} '{shown}' is not a whole number")
    }))
}

/// Skips whitespace and `#` comments, then reads a decimal number (at most 10 digits).
fn next_number(bytes: &[u8], pos: &mut usize) -> Option<u64> {
    skip_blanks(bytes, pos);
    bytes.get(*pos)?;
    let start = *pos;
    let mut v: u64 = 0;
    while let Some(&b) = bytes.get(*pos) {
        if !b.is_ascii_digit() || *pos - start >= 10 {
            break;
        }
        v = v * 10 + (b - b'0') as u64;
        *pos += 1;
    }
    // A number must end at whitespace, a comment or the end of the file.
    let ends_well = matches!(bytes.get(*pos), None | Some(b'#')) || bytes[*pos].is_ascii_whitespace();
    (*pos > start && ends_well).then_some(v)
}

/// Moves `pos` past whitespace and `#` comments.
fn skip_blanks(bytes: &[u8], pos: &mut usize) {
    while let Some(&b) = bytes.get(*pos) {
        match b {
            b if b.is_ascii_whitespace() => *pos += 1,
            b'#' => {
                while !matches!(bytes.get(*pos), None | Some(b'\n') | Some(b'\r')) {
                    *pos += 1;
                }
            }
            _ => break,
        }
    }
}

/// Reads a ROS map YAML file.
///
/// ```
/// let y = amrplan::io::pgm::parse_map_yaml("image: lab.pgm\nresolution: 0.05\norigin: [-1.0, 2.5, 0.0]\n").unwrap();
/// assert_eq!((y.image.as_str(), y.resolution_m, y.origin.x), ("lab.pgm", 0.05, -1.0));
/// assert_eq!(y.occupied_thresh, 0.65);
/// ```
pub fn parse_map_yaml(text: &str) -> Result<MapYaml, PgmError> {
    Limits::default().check_input("map YAML file", text.len()).map_err(|e| yaml_err(0, e.to_string()))?;
    // YAML allows a byte-order mark at the start; it is no part of the first key.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let entries: Vec<(usize, String)> = match flow_mapping(text)? {
        Some(entries) => entries,
        None => text.lines().enumerate().map(|(i, l)| (i + 1, strip_comment(l).to_string())).collect(),
    };
    let mut image = None;
    let mut resolution = None;
    let mut origin: Option<(usize, Vec<f64>)> = None;
    let mut occupied_thresh = (0usize, 0.65);
    let mut free_thresh = (0usize, 0.196);
    let mut negate = false;
    let mut mode = MapMode::Trinary;
    let mut seen: Vec<(&str, usize)> = Vec::new();
    let mut lines = entries.iter().map(|(n, l)| (*n, l.as_str())).peekable();
    while let Some((n, line)) = lines.next() {
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed == "---" || trimmed == "..." {
            continue;
        }
        if line.starts_with([' ', '\t']) {
            return Err(yaml_err(
                n,
                format!("unexpected indented line '{trimmed}'; map YAML files are flat 'key: value' lines"),
            ));
        }
        let (key, value) =
            trimmed.split_once(':').ok_or_else(|| yaml_err(n, format!("'{trimmed}' is not a 'key: value' line")))?;
        let (key, value) = (key.trim(), unquote(value.trim()));
        // A key given twice is refused, as YAML requires, rather than the last one winning.
        if let Some(&(_, first)) = seen.iter().find(|(k, _)| *k == key) {
            return Err(yaml_err(n, format!("'{key}' is given twice (first on line {first}); keep one")));
        }
        seen.push((key, n));
        match key {
            "image" => {
                if value.is_empty() {
                    return Err(yaml_err(n, "'image' needs a file name"));
                }
                image = Some(value.to_string());
            }
            "resolution" => resolution = Some((n, number(n, key, value)?)),
            "origin" => {
                let items = if value.is_empty() {
                    // Block list: the following "- v" lines.
                    let mut items = Vec::new();
                    while let Some((m, l)) = lines.peek() {
                        let t = l.trim();
                        if let Some(item) = t.strip_prefix('-') {
                            items.push(number(*m, key, item.trim())?);
                            lines.next();
                        } else if t.is_empty() {
                            lines.next();
                        } else {
                            break;
                        }
                    }
                    items
                } else {
                    let inner = value
                        .strip_prefix('[')
                        .and_then(|v| v.strip_suffix(']'))
                        .ok_or_else(|| yaml_err(n, format!("origin '{value}' should be a list like [x, y, yaw]")))?;
                    inner.split(',').map(|v| number(n, key, v.trim())).collect::<Result<Vec<_>, _>>()?
                };
                origin = Some((n, items));
            }
            "occupied_thresh" => occupied_thresh = (n, number(n, key, value)?),
            "free_thresh" => free_thresh = (n, number(n, key, value)?),
            "negate" => {
                negate = match value.to_ascii_lowercase().as_str() {
                    "0" | "false" | "no" | "off" => false,
                    "1" | "true" | "yes" | "on" => true,
                    _ => return Err(yaml_err(n, format!("negate '{value}' should be 0 or 1"))),
                }
            }
            "mode" => {
                mode = match value {
                    "trinary" => MapMode::Trinary,
                    "scale" => MapMode::Scale,
                    "raw" => MapMode::Raw,
                    _ => return Err(yaml_err(n, format!("mode '{value}' should be trinary, scale or raw"))),
                }
            }
            _ => {}
        }
    }
    let image = image.ok_or_else(|| yaml_err(0, "the 'image' key is missing; add 'image: <file>.pgm'"))?;
    let (rn, resolution_m) = resolution
        .ok_or_else(|| yaml_err(0, "the 'resolution' key is missing; add e.g. 'resolution: 0.05' (metres per cell)"))?;
    RESOLUTION_M.check("resolution", resolution_m).map_err(|e| yaml_err(rn, e.to_string()))?;
    let (origin, origin_yaw_rad) = match origin {
        None => (Point::ORIGIN, 0.0),
        Some((n, v)) => match v[..] {
            [x, y] => (Point::new(x, y), 0.0),
            [x, y, yaw] => (Point::new(x, y), yaw),
            _ => return Err(yaml_err(n, format!("origin has {} numbers; give [x, y, yaw]", v.len()))),
        },
    };
    for (name, (n, t)) in [("occupied_thresh", occupied_thresh), ("free_thresh", free_thresh)] {
        if !(0.0..=1.0).contains(&t) {
            return Err(yaml_err(n, format!("{name} {t} must lie between 0 and 1")));
        }
    }
    if free_thresh.1 > occupied_thresh.1 {
        return Err(yaml_err(
            free_thresh.0,
            format!(
                "free_thresh {} is above occupied_thresh {}; a pixel cannot be both (the usual values are 0.196 and 0.65)",
                free_thresh.1, occupied_thresh.1
            ),
        ));
    }
    Ok(MapYaml {
        image,
        resolution_m,
        origin,
        origin_yaw_rad,
        occupied_thresh: occupied_thresh.1,
        free_thresh: free_thresh.1,
        negate,
        mode,
    })
}

/// A document written as one flow mapping (`{image: map.pgm, resolution: 0.05, origin: [0, 0,
/// 0]}`, on one line or several) split into its `key: value` entries, each with the line its key
/// is on; `None` for a block document.
fn flow_mapping(text: &str) -> Result<Option<Vec<(usize, String)>>, PgmError> {
    let body: Vec<(usize, &str)> = text.lines().enumerate().map(|(i, l)| (i + 1, strip_comment(l))).collect();
    let Some(&(first, open)) = body.iter().find(|(_, l)| !l.trim().is_empty() && l.trim() != "---") else {
        return Ok(None);
    };
    if !open.trim_start().starts_with('{') {
        return Ok(None);
    }
    // Split at the commas of depth 1, outside quotes and brackets.
    let mut entries: Vec<(usize, String)> = Vec::new();
    let (mut depth, mut quote, mut closed) = (0i32, None, None);
    let mut current = (first, String::new());
    for &(n, line) in body.iter().filter(|(n, _)| *n >= first) {
        for ch in line.chars() {
            if closed.is_some() {
                if !ch.is_whitespace() {
                    return Err(yaml_err(n, format!("'{ch}' after the closing '}}' of the mapping; remove it")));
                }
                continue;
            }
            match (ch, quote) {
                (c, Some(q)) if c == q => quote = None,
                (_, Some(_)) => {}
                ('"' | '\'', None) => quote = Some(ch),
                ('{', None) if depth == 0 => {
                    depth = 1;
                    current = (n, String::new());
                    continue;
                }
                ('{' | '[', None) => depth += 1,
                ('}', None) if depth == 1 => {
                    closed = Some(n);
                    entries.push(std::mem::take(&mut current));
                    continue;
                }
                ('}' | ']', None) => depth -= 1,
                (',', None) if depth == 1 => {
                    entries.push(std::mem::replace(&mut current, (n, String::new())));
                    continue;
                }
                _ => {}
            }
            if current.1.trim().is_empty() && !ch.is_whitespace() {
                current.0 = n;
            }
            current.1.push(ch);
        }
        current.1.push(' ');
    }
    if closed.is_none() {
        return Err(yaml_err(first, "the mapping that starts with '{' is never closed with '}'"));
    }
    entries.retain(|(_, e)| !e.trim().is_empty());
    Ok(Some(entries.into_iter().map(|(n, e)| (n, e.trim().to_string())).collect()))
}

/// Drops a `#` comment that is not inside quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    for (i, ch) in line.char_indices() {
        match (ch, quote) {
            ('"' | '\'', None) => quote = Some(ch),
            (c, Some(q)) if c == q => quote = None,
            ('#', None) if i == 0 || line[..i].ends_with([' ', '\t']) => return &line[..i],
            _ => {}
        }
    }
    line
}

fn unquote(v: &str) -> &str {
    for q in ['"', '\''] {
        if let Some(inner) = v.strip_prefix(q).and_then(|v| v.strip_suffix(q)) {
            return inner;
        }
    }
    v
}

fn number(line: usize, key: &str, v: &str) -> Result<f64, PgmError> {
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| yaml_err(line, format!("{key}: '{v}' is not a number")))
}

/// Whether a pixel is an obstacle, free, or unknown, by the ROS rules (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelClass {
    /// Above `occupied_thresh`.
    Occupied,
    /// Below `free_thresh`.
    Free,
    /// In between (or above 100 in raw mode).
    Unknown,
}

impl MapYaml {
    /// Classifies one pixel value of an image with maximum value `maxval`.
    pub fn classify(&self, value: u8, maxval: u8) -> PixelClass {
        let p = match self.mode {
            MapMode::Raw => {
                if value > 100 {
                    return PixelClass::Unknown;
                }
                value as f64 / 100.0
            }
            MapMode::Trinary | MapMode::Scale => {
                let shade = value as f64 / maxval.max(1) as f64;
                if self.negate { shade } else { 1.0 - shade }
            }
        };
        if p > self.occupied_thresh {
            PixelClass::Occupied
        } else if p < self.free_thresh {
            PixelClass::Free
        } else {
            PixelClass::Unknown
        }
    }
}

/// Reads a ROS map: the parsed YAML and the bytes of its PGM image.
///
/// ```
/// use amrplan::io::pgm::{load_ros_map, parse_map_yaml};
/// let yaml = parse_map_yaml("image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n").unwrap();
/// // Black = occupied, white = free, mid-grey (205, as map_saver writes) = unknown.
/// let map = load_ros_map(&yaml, b"P5 3 1 255 \x00\xfe\xcd").unwrap();
/// assert_eq!(map.grid.to_string(), "#.#\n");
/// assert_eq!(map.unknown_cells, 1);
/// assert_eq!(map.frame.origin, amrplan::geom::Point::new(1.0, 2.0));
/// ```
pub fn load_ros_map(yaml: &MapYaml, pgm: &[u8]) -> Result<RosMap, PgmError> {
    load_ros_map_with(yaml, pgm, &Limits::default())
}

/// Reads a ROS map within `limits` (see [`parse_pgm_with`]).
pub fn load_ros_map_with(yaml: &MapYaml, pgm: &[u8], limits: &Limits) -> Result<RosMap, PgmError> {
    let image = parse_pgm_with(pgm, limits)?;
    let mut unknown_cells = 0;
    let blocked = image
        .pixels
        .iter()
        .map(|&v| match yaml.classify(v, image.maxval) {
            PixelClass::Occupied => true,
            PixelClass::Free => false,
            PixelClass::Unknown => {
                unknown_cells += 1;
                true
            }
        })
        .collect();
    let grid = OccupancyGrid::from_blocked(image.width, image.height, blocked).map_err(|e| image_err(e.to_string()))?;
    let frame = GridFrame { origin: yaml.origin, resolution_m: yaml.resolution_m, height_cells: image.height };
    Ok(RosMap { grid, frame, unknown_cells })
}

/// Writes a grid as a binary PGM the way ROS `map_saver` does: 0 (black) for obstacles, 254 for
/// free cells.
pub fn write_pgm(grid: &OccupancyGrid) -> Vec<u8> {
    let mut out = format!("P5\n# amrplan\n{} {}\n255\n", grid.width(), grid.height()).into_bytes();
    out.extend(grid.blocked().iter().map(|&b| if b { 0u8 } else { 254 }));
    out
}

/// Writes the YAML file for an image written by [`write_pgm`].
pub fn write_map_yaml(image: &str, frame: &GridFrame) -> String {
    format!(
        "image: {image}\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
        frame.resolution_m, frame.origin.x, frame.origin.y
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_given_twice_is_refused_with_both_lines() {
        let err = parse_map_yaml("image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nresolution: 0.2\n").unwrap_err();
        assert_eq!(
            err,
            PgmError::Yaml { line: 4, message: "'resolution' is given twice (first on line 2); keep one".into() }
        );
        let err = parse_map_yaml("{image: a.pgm, resolution: 0.1, image: b.pgm}").unwrap_err();
        assert!(err.to_string().contains("'image' is given twice"), "{err}");
        assert!(parse_map_yaml("image: a.pgm\nresolution: 0.1\n").is_ok());
    }

    #[test]
    fn comments_everywhere_in_the_header() {
        let img = parse_pgm(b"P5#c\n# size\n2 # w\n1\n#max\n255\n\x10\x20").unwrap();
        assert_eq!(img.pixels, vec![0x10, 0x20]);
    }

    #[test]
    fn absurd_sizes_are_refused_before_allocation() {
        let err = parse_pgm(b"P5 100000 100000 255 \x00").unwrap_err();
        assert!(err.to_string().contains("limit"), "{err}");
        let err = parse_pgm(b"P2 4000 4000 255 0 0 0").unwrap_err();
        assert!(err.to_string().contains("truncated"), "{err}");
        let err = parse_pgm(b"P5 3 3 255 \x00\x00").unwrap_err();
        assert!(err.to_string().contains("truncated"), "{err}");
    }

    #[test]
    fn negate_and_raw_modes() {
        let mut y = parse_map_yaml("image: a.pgm\nresolution: 1\nnegate: 1\n").unwrap();
        assert_eq!(y.classify(255, 255), PixelClass::Occupied);
        assert_eq!(y.classify(0, 255), PixelClass::Free);
        y.mode = MapMode::Raw;
        assert_eq!(y.classify(100, 255), PixelClass::Occupied);
        assert_eq!(y.classify(0, 255), PixelClass::Free);
        assert_eq!(y.classify(50, 255), PixelClass::Unknown);
        assert_eq!(y.classify(255, 255), PixelClass::Unknown);
    }
}
