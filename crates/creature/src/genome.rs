//! [`Kind`], [`Genome`]: every decision the generator makes, as plain serde data.
//!
//! [`Genome::sample`] is the only place in the crate where randomness is used. Everything
//! downstream ([`crate::build()`]) is a pure function of the genome, so a genome saved as JSON
//! regenerates the same creature, byte for byte, and can be edited by hand.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use crate::body::BaseBody;
pub use crate::kind::Kind;
use crate::limb_genes::Limbs;

/// The version of the genome format written by this crate. A genome with another version
/// is rejected by [`Genome::validate`].
pub const GENOME_VERSION: u32 = 1;

/// Number of slices of the free-form-deformation lattice along the body (its `z` axis).
pub const FFD_SLICES: usize = 11;

impl std::str::FromStr for Kind {
    type Err = GenomeError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "walking" | "walker" | "walk" => Ok(Kind::Walking),
            "flying" | "flyer" | "fly" => Ok(Kind::Flying),
            "swimming" | "swimmer" | "swim" => Ok(Kind::Swimming),
            _ => Err(GenomeError::UnknownKind(cut(s, QUOTE_LIMIT))),
        }
    }
}

/// The creature's three colours, linear RGB, each channel in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Palette {
    /// Colour of the back and sides.
    pub back: [f32; 3],
    /// Colour of the belly, blended in towards the underside.
    pub belly: [f32; 3],
    /// Colour of the stripes and the head's markings.
    pub accent: [f32; 3],
}

/// Gait genes, each in `[0, 1]` (see [`crate::anim::gait`]). Older genomes without them read
/// as [`GaitGenes::default`]: a biped that walks, a quadruped that gallops leading left.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitGenes {
    /// Bipeds hop, kangaroo style, below [`crate::anim::gait::HOP_SHARE`].
    pub hop: f32,
    /// Quadrupeds bound rather than gallop above 0.5.
    pub bound: f32,
    /// Leading leg of gallops and bounds: left below 0.5.
    pub lead: f32,
}

impl Default for GaitGenes {
    fn default() -> Self {
        GaitGenes { hop: 0.5, bound: 0.25, lead: 0.25 }
    }
}

/// Every decision of the generator for one creature. Plain data: edit it, save it as JSON,
/// breed it; [`crate::build()`] turns it into a [`crate::Creature`].
///
/// Ranges are checked by [`Genome::validate`]; [`Genome::sample`] draws from narrower,
/// per-kind ranges inside them. Both ranges of every gene are stated once, in
/// [`crate::gene_spec`].
///
/// Reading JSON ([`Genome::from_json`]) refuses unknown fields at every level, so a misspelt
/// gene is an error rather than silently left at nothing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Genome {
    /// Format version; must be [`GENOME_VERSION`].
    pub version: u32,
    /// How the creature moves.
    pub kind: Kind,
    /// The seed this genome was sampled from, if any (provenance only; [`crate::build()`] ignores it).
    #[serde(default)]
    pub seed: Option<u64>,
    /// The three base bodies that are blended (thesis 4.1.1); must be distinct.
    pub bodies: [BaseBody; 3],
    /// Blend weights of `bodies`, each in `[0, 1]`, summing to 1.
    pub weights: [f32; 3],
    /// Sideways (x) scale of each lattice slice, tail to head, in `[0.3, 2]`.
    pub ffd_x: [f32; FFD_SLICES],
    /// Vertical (y) scale of each lattice slice, tail to head, in `[0.3, 2]`.
    pub ffd_y: [f32; FFD_SLICES],
    /// Spacing of consecutive lattice slices along z, relative to the rest spacing, in
    /// `[0.3, 2]`; slices are placed by accumulating these, so they never cross.
    pub ffd_z: [f32; FFD_SLICES - 1],
    /// Gap between belly and ground, as a fraction of the kind's range, in `[0, 1]`.
    pub ride_height: f32,
    /// Bend of each neck bone as a fraction of the per-bone limit (200° / bone count), in
    /// `[-1, 1]`; positive lifts the head.
    pub neck_bend: f32,
    /// Bend of each tail bone as a fraction of the per-bone limit, in `[-1, 1]`; positive lifts the tail.
    pub tail_bend: f32,
    /// Head radius relative to the neck's half-width at the second neck bone, in `[0.6, 1.6]`.
    pub head_size: f32,
    /// Uniform scale of the whole creature, in `[0.5, 2]`.
    pub scale: f32,
    /// Random factor on the scale-derived speed, in `[0.5, 2]`.
    pub speed_factor: f32,
    /// Colours.
    pub palette: Palette,
    /// Number of accent stripes across the back, in `0..=8`.
    pub stripes: u8,
    /// The limb plan; its variant must match `kind`.
    pub limbs: Limbs,
    /// How it walks, for walkers (ignored by other kinds).
    #[serde(default)]
    pub gait: GaitGenes,
    /// The head's shape, eyes and ornaments.
    #[serde(default)]
    pub head: crate::head::HeadGenes,
    /// The skin's patterns.
    #[serde(default)]
    pub paint: crate::paint::PaintGenes,
    /// Plates, spines, a sail or a shell on the back, a club or tuft on the tail, toes,
    /// claws or hooves on the feet.
    #[serde(default)]
    pub accessories: crate::accessories::AccessoryGenes,
    /// A swimmer's body profile and extra fins (other kinds ignore them).
    #[serde(default)]
    pub fish: crate::fish::FishGenes,
}

/// A gene out of range, or an input that cannot be read as a genome.
///
/// Every message is one line and a few hundred characters at most, whatever the input: a
/// piece of the input quoted in it is cut to [`QUOTE_LIMIT`] characters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenomeError {
    /// A number outside its allowed range.
    #[error("genome field `{field}` is {value}, allowed range is {range}")]
    OutOfRange {
        /// The field's path, e.g. `ffd_x[3]`.
        field: String,
        /// The offending value.
        value: String,
        /// The allowed range, e.g. `[0.3, 2]`.
        range: String,
    },
    /// The three base bodies must differ.
    #[error("genome field `bodies` names `{0}` twice; the three base bodies must differ")]
    DuplicateBody(String),
    /// The genome format version is not the one this crate reads.
    #[error("genome field `version` is {0}, this build reads version {GENOME_VERSION}")]
    Version(u32),
    /// Two parents of different kinds, which [`Genome::cross`] cannot breed.
    #[error("cannot cross a {a} genome with a {b} one; both parents must be of the same kind")]
    CrossKinds {
        /// The first parent's kind.
        a: Kind,
        /// The second parent's kind.
        b: Kind,
    },
    /// A kind name that is not walking, flying or swimming.
    #[error("unknown kind `{0}`; expected walking, flying or swimming")]
    UnknownKind(String),
    /// A JSON key that is not a field of the genome format (a misspelt gene, say).
    #[error("genome field `{field}` is unknown{}{}", suggestion.as_ref().map_or(String::new(), |s| format!(" (did you mean `{s}`?)")), at(*line, *column))]
    UnknownField {
        /// The field's path, e.g. `limbs.walking.legs.raech` (keys cut to [`QUOTE_LIMIT`]).
        field: String,
        /// The known field of the same object nearest in spelling, if one is near.
        suggestion: Option<String>,
        /// Line of the input where it was found (1-based; 0 when not read from text).
        line: usize,
        /// Column of the input where it was found (1-based; 0 when not read from text).
        column: usize,
    },
    /// A field the genome format requires is absent.
    #[error("genome field `{field}` is missing{}", at(*line, *column))]
    MissingField {
        /// The field's path, e.g. `limbs.walking.legs.reach`.
        field: String,
        /// Line of the input where its object ends (0 when not read from text).
        line: usize,
        /// Column of the input where its object ends (0 when not read from text).
        column: usize,
    },
    /// JSON that does not parse as a genome: a syntax error, or a value of the wrong type.
    #[error("genome JSON is invalid{}{}: {message}", if field.is_empty() { String::new() } else { format!(" at `{field}`") }, at(*line, *column))]
    Json {
        /// The path of the field being read, e.g. `limbs.walking.legs.reach`; empty at the top.
        field: String,
        /// What is wrong, with quoted input cut to [`QUOTE_LIMIT`] characters.
        message: String,
        /// Line of the input (1-based; 0 when not read from text).
        line: usize,
        /// Column of the input (1-based; 0 when not read from text).
        column: usize,
    },
}

/// Most characters of one piece of input (a string, a key) quoted in an error message;
/// longer ones are cut and end in `…`.
pub const QUOTE_LIMIT: usize = 40;

/// Most characters of the free-text part of an error message (serde's description).
const MESSAGE_LIMIT: usize = 240;

/// Most characters of a field path in an error message.
const PATH_LIMIT: usize = 120;

fn at(line: usize, column: usize) -> String {
    if line == 0 { String::new() } else { format!(" (line {line}, column {column})") }
}

/// `s` made safe to quote in a one-line message: control characters escaped, and cut to
/// `max` characters plus `…`.
fn cut(s: &str, max: usize) -> String {
    let mut out = String::new();
    let mut count = 0;
    for ch in s.chars() {
        let escaped: Vec<char> = if ch.is_control() { ch.escape_default().collect() } else { vec![ch] };
        if count + escaped.len() > max {
            out.push('…');
            break;
        }
        count += escaped.len();
        out.extend(escaped);
    }
    out
}

/// `msg` with every quoted span (between `"` or between `` ` ``) cut to [`QUOTE_LIMIT`]
/// characters, control characters escaped, and the whole cut to `MESSAGE_LIMIT`.
fn shorten(msg: &str) -> String {
    let mut out = String::new();
    let mut chars = msg.chars().peekable();
    while let Some(ch) = chars.next() {
        if ch != '"' && ch != '`' {
            out.push(ch);
            continue;
        }
        let mut quoted = String::new();
        let mut closed = false;
        while let Some(c) = chars.next() {
            if c == ch {
                closed = true;
                break;
            }
            quoted.push(c);
            // An escaped quote (Debug formatting) does not end a double-quoted span.
            if c == '\\'
                && ch == '"'
                && let Some(e) = chars.next()
            {
                quoted.push(e);
            }
        }
        out.push(ch);
        out.push_str(&cut(&quoted, QUOTE_LIMIT));
        if closed {
            out.push(ch);
        }
    }
    cut(&out, MESSAGE_LIMIT)
}

/// A field path as the range errors write it: `limbs.walking.legs.reach`, `ffd_x[3]`.
fn path_string(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(&cut(key, QUOTE_LIMIT));
            }
            Segment::Unknown => out.push_str(if out.is_empty() { "?" } else { ".?" }),
        }
    }
    cut(&out, PATH_LIMIT)
}

/// The token of `json` starting at 1-based `line` and `column` (serde_json's position of a
/// syntax error), cut to [`QUOTE_LIMIT`]; `None` where there is none.
fn token_at(json: &str, line: usize, column: usize) -> Option<String> {
    let text = json.split('\n').nth(line.checked_sub(1)?)?.get(column.checked_sub(1)?..)?;
    let end = text.find(|c: char| c.is_whitespace() || ",:[]{}\"".contains(c)).unwrap_or(text.len());
    (end > 0).then(|| cut(&text[..end], QUOTE_LIMIT))
}

fn join(path: &str, name: &str) -> String {
    let name = cut(name, QUOTE_LIMIT);
    if path.is_empty() { name } else { cut(&format!("{path}.{name}"), PATH_LIMIT) }
}

/// The serde message of `e` without serde_json's own " at line L column C" suffix.
fn bare_message(e: &serde_json::Error) -> String {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    full.strip_suffix(&suffix).map_or_else(|| full.clone(), str::to_owned)
}

/// The text between the first pair of backticks after `prefix`, for serde's
/// "unknown field `x`, expected …" and "missing field `x`" messages, and the rest after it.
fn backticked<'a>(msg: &'a str, prefix: &str) -> Option<(&'a str, &'a str)> {
    let rest = msg.strip_prefix(prefix)?;
    // serde does not escape the name, so take the last "`" that ends the name: the one before
    // ", expected" / ", there are no fields", or the very last.
    let end = [rest.rfind("`, expected"), rest.rfind("`, there are no fields")]
        .into_iter()
        .flatten()
        .min()
        .or_else(|| rest.rfind('`'))?;
    Some((&rest[..end], &rest[end + 1..]))
}

/// The candidates serde lists after "expected" in an unknown-field message.
fn expected_names(tail: &str) -> Vec<&str> {
    tail.split('`').skip(1).step_by(2).collect()
}

/// Edit distance between two short names, for "did you mean": insertions, deletions,
/// substitutions and swaps of two neighbours (`scael` → `scale`) count one each.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        for j in 0..=b.len() {
            d[i * w + j] = if i == 0 || j == 0 {
                i + j
            } else {
                let mut best = (d[(i - 1) * w + j - 1] + usize::from(a[i - 1] != b[j - 1]))
                    .min(d[(i - 1) * w + j] + 1)
                    .min(d[i * w + j - 1] + 1);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    best = best.min(d[(i - 2) * w + j - 2] + 1);
                }
                best
            };
        }
    }
    d[a.len() * w + b.len()]
}

/// The expected name nearest `name`, if within a third of its length (at least 1, at most 3
/// edits).
fn suggest(name: &str, expected: &[&str]) -> Option<String> {
    if name.chars().count() > 2 * QUOTE_LIMIT {
        return None;
    }
    let limit = (name.chars().count() / 3).clamp(1, 3);
    expected
        .iter()
        .map(|e| (edit_distance(name, e), *e))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, e)| e.to_owned())
}

impl GenomeError {
    /// The error for a JSON input that failed to deserialise, naming the field's path.
    fn from_serde(e: &serde_path_to_error::Error<serde_json::Error>) -> GenomeError {
        let inner = e.inner();
        let (line, column) = (inner.line(), inner.column());
        let path = path_string(e.path());
        let msg = bare_message(inner);
        if inner.is_data() {
            if let Some((name, tail)) = backticked(&msg, "unknown field `") {
                let suggestion = suggest(name, &expected_names(tail));
                // The path ends with the unknown key where serde's derived reader refused it,
                // at the object holding it where a hand-written reader did (`limbs`).
                let ends_with_key = matches!(e.path().iter().next_back(),
                    Some(serde_path_to_error::Segment::Map { key }) if key == name);
                let field = if ends_with_key { path } else { join(&path, name) };
                return GenomeError::UnknownField { field, suggestion, line, column };
            }
            if let Some((name, _)) = backticked(&msg, "missing field `") {
                return GenomeError::MissingField { field: join(&path, name), line, column };
            }
        }
        GenomeError::Json { field: path, message: shorten(&msg), line, column }
    }
}

pub(crate) fn check(field: &str, value: f32, lo: f32, hi: f32) -> Result<(), GenomeError> {
    // `contains` is false for NaN, so NaN is rejected too.
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(GenomeError::OutOfRange {
            field: field.to_owned(),
            value: value.to_string(),
            range: format!("[{lo}, {hi}]"),
        })
    }
}

pub use crate::gene_spec::FFD_RANGE;

fn hsv(h: f32, s: f32, v: f32) -> [f32; 3] {
    let h6 = (h.rem_euclid(1.0)) * 6.0;
    let c = v * s;
    let x = c * (1.0 - (h6 % 2.0 - 1.0).abs());
    let (r, g, b) = match h6 as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [(r + m).clamp(0.0, 1.0), (g + m).clamp(0.0, 1.0), (b + m).clamp(0.0, 1.0)]
}

impl Genome {
    /// Draws a genome for `kind` from `seed`. The same kind and seed always give the same genome
    /// (PCG-64 MCG from `rand_pcg`, independent of platform); different kinds with the same seed
    /// give unrelated genomes.
    #[must_use]
    pub fn sample(kind: Kind, seed: u64) -> Genome {
        use crate::gene_spec as spec;
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(32));

        // Three distinct base bodies (partial Fisher–Yates), random weights normalised to 1.
        let mut pool = BaseBody::ALL;
        for i in 0..3 {
            let j = rng.random_range(i..pool.len());
            pool.swap(i, j);
        }
        let bodies = [pool[0], pool[1], pool[2]];
        let raw: [f32; 3] = std::array::from_fn(|_| spec::WEIGHT_FLOOR + rng.random::<f32>());
        let weights = normalise3(raw);

        let ffd_x = std::array::from_fn(|_| spec::FFD_X.draw(kind, &mut rng));
        let ffd_y = std::array::from_fn(|_| spec::FFD_Y.draw(kind, &mut rng));
        let ffd_z = std::array::from_fn(|_| spec::FFD_Z.draw(kind, &mut rng));
        let ride_height = spec::RIDE_HEIGHT.draw(kind, &mut rng);
        // Swimmers draw neither bend.
        let neck_bend = spec::NECK_BEND.draw(kind, &mut rng);
        let tail_bend = spec::TAIL_BEND.draw(kind, &mut rng);
        let head_size = spec::HEAD_SIZE.draw(kind, &mut rng);
        let scale = spec::SCALE.draw(kind, &mut rng);
        let speed_factor = spec::SPEED_FACTOR.draw(kind, &mut rng);

        let mut range = |r: (f32, f32)| spec::uniform(r, &mut rng);
        let hue = range(spec::HUE);
        let back = hsv(hue, range(spec::BACK_SATURATION), range(spec::BACK_VALUE));
        let belly = hsv(hue + range(spec::BELLY_HUE_SHIFT), range(spec::BELLY_SATURATION), range(spec::BELLY_VALUE));
        let accent_hue = if range(spec::UNIT) < spec::ACCENT_COMPLEMENT_ODDS {
            hue + spec::ACCENT_COMPLEMENT
        } else {
            hue + range(spec::ACCENT_HUE_SHIFT)
        };
        let accent = hsv(accent_hue, range(spec::ACCENT_SATURATION), range(spec::ACCENT_VALUE));
        let stripes = spec::STRIPES.draw(&mut rng);
        let mut limbs = Limbs::sample(kind, &mut rng);
        // Gait genes come from a stream of their own, so adding them changed no other gene.
        let mut gait_rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(17) ^ 0x6761_6974);
        let gait = GaitGenes {
            hop: spec::GAIT_HOP.draw(kind, &mut gait_rng),
            bound: spec::GAIT_BOUND.draw(kind, &mut gait_rng),
            lead: spec::GAIT_LEAD.draw(kind, &mut gait_rng),
        };
        // So do the head genes.
        let mut head_rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(23) ^ 0x6865_6164);
        let head = crate::head::HeadGenes::sample(kind, &mut head_rng);
        let mut paint_rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(29) ^ 0x7061_696e);
        let paint = crate::paint::PaintGenes::sample(kind, &mut paint_rng);
        let mut accessory_rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(37) ^ 0x6163_6365);
        let accessories = crate::accessories::AccessoryGenes::sample(kind, &mut accessory_rng);
        // The fish genes, and the tail fin's shape to suit them: the limb plan's own draw of
        // the tail style (two shapes) is still made, so no later gene moves, and replaced.
        let mut fish_rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(41) ^ 0x6669_7368);
        let (fish, tail_style) = crate::fish::FishGenes::sample(kind, &mut fish_rng);
        if let Limbs::Swimming(s) = &mut limbs {
            s.tail.style = tail_style;
        }
        // And so does standing on the toes.
        if let Limbs::Walking(w) = &mut limbs {
            let mut leg_rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(43) ^ 0x6c65_6773);
            let digitigrade = crate::limb_genes::sample_digitigrade(&mut leg_rng);
            if w.legs.knee == crate::limb_genes::Knee::Forward {
                w.legs.digitigrade = digitigrade;
            }
        }

        Genome {
            version: GENOME_VERSION,
            kind,
            seed: Some(seed),
            bodies,
            weights,
            ffd_x,
            ffd_y,
            ffd_z,
            ride_height,
            neck_bend,
            tail_bend,
            head_size,
            scale,
            speed_factor,
            palette: Palette { back, belly, accent },
            stripes,
            limbs,
            gait,
            head,
            paint,
            accessories,
            fish,
        }
    }

    /// Checks every gene against its allowed range (the rows of [`Genome::ranges`]); the
    /// error names the first field that is out of range and the range it must lie in. Every genome it accepts builds a creature
    /// that passes the rest checks of [`crate::quality::audit`] (property-tested over the
    /// whole accepted space, `tests/accepted_space.rs`).
    pub fn validate(&self) -> Result<(), GenomeError> {
        if self.version != GENOME_VERSION {
            return Err(GenomeError::Version(self.version));
        }
        for i in 0..3 {
            for j in i + 1..3 {
                if self.bodies[i] == self.bodies[j] {
                    return Err(GenomeError::DuplicateBody(self.bodies[i].name().to_owned()));
                }
            }
        }
        self.limbs.validate(self.kind)?;
        // Every gene against the range the walk gives it (the range table's rows).
        crate::genes::check_body(self)?;
        let sum: f32 = self.weights.iter().sum();
        if (sum - 1.0).abs() > 1e-3 {
            return Err(GenomeError::OutOfRange {
                field: "weights".into(),
                value: format!("summing to {sum}"),
                range: "a sum of 1 (within 0.001)".into(),
            });
        }
        Ok(())
    }

    /// The genome as pretty-printed JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a genome always serialises")
    }

    /// Reads a genome from JSON text and validates it. Unknown fields are refused; every
    /// error names the field's path (`limbs.walking.legs.reach`) and, for text, the line and
    /// column, in one line of bounded length.
    pub fn from_json(json: &str) -> Result<Genome, GenomeError> {
        let mut de = serde_json::Deserializer::from_str(json);
        let g: Genome = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let mut err = GenomeError::from_serde(&e);
            // "expected value" alone does not say what was there instead (a NaN, say).
            if let GenomeError::Json { message, line, column, .. } = &mut err
                && e.inner().is_syntax()
                && message == "expected value"
                && let Some(found) = token_at(json, *line, *column)
            {
                message.push_str(&format!(", found `{found}`"));
                if ["nan", "-nan", "inf", "-inf", "infinity", "-infinity"]
                    .contains(&found.to_ascii_lowercase().as_str())
                {
                    message.push_str(" (not a JSON number)");
                }
            }
            err
        })?;
        // Trailing characters after the genome, as `serde_json::from_str` refuses them.
        de.end().map_err(|e| GenomeError::Json {
            field: String::new(),
            message: shorten(&bare_message(&e)),
            line: e.line(),
            column: e.column(),
        })?;
        g.validate()?;
        Ok(g)
    }

    /// Reads a genome from an already parsed JSON value (the `genome` of a `.glb`'s extras,
    /// say) and validates it, with the errors of [`Genome::from_json`] (without line and
    /// column, which a value does not have).
    pub fn from_json_value(value: &serde_json::Value) -> Result<Genome, GenomeError> {
        let g: Genome = serde_path_to_error::deserialize(value).map_err(|e| GenomeError::from_serde(&e))?;
        g.validate()?;
        Ok(g)
    }
}

pub(crate) fn normalise3(w: [f32; 3]) -> [f32; 3] {
    let sum = w[0] + w[1] + w[2];
    let a = w[0] / sum;
    let b = w[1] / sum;
    [a, b, (1.0 - a - b).max(0.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_is_deterministic_and_valid() {
        for kind in Kind::ALL {
            for seed in 0..200 {
                let a = Genome::sample(kind, seed);
                assert_eq!(a, Genome::sample(kind, seed));
                a.validate().unwrap_or_else(|e| panic!("{kind} seed {seed}: {e}"));
            }
        }
        assert_ne!(Genome::sample(Kind::Walking, 1), Genome::sample(Kind::Walking, 2));
    }

    #[test]
    fn blend_weights_sum_to_one() {
        for seed in 0..500 {
            let g = Genome::sample(Kind::Flying, seed);
            let sum: f32 = g.weights.iter().sum();
            assert!((sum - 1.0).abs() < 1e-6, "seed {seed}: sum {sum}");
            assert!(g.weights.iter().all(|w| *w > 0.0));
        }
    }

    #[test]
    fn json_round_trip_is_lossless() {
        for kind in Kind::ALL {
            for seed in [0, 1, 42, u64::MAX] {
                let g = Genome::sample(kind, seed);
                let back = Genome::from_json(&g.to_json()).unwrap();
                assert_eq!(g, back);
                // Bit-exact floats, not just approximately equal.
                assert_eq!(g.ffd_x.map(f32::to_bits), back.ffd_x.map(f32::to_bits));
                assert_eq!(g.to_json(), back.to_json());
            }
        }
    }

    #[test]
    fn validate_names_the_field_and_range() {
        let mut g = Genome::sample(Kind::Walking, 3);
        g.ffd_y[4] = 7.5;
        let e = g.validate().unwrap_err().to_string();
        assert!(e.contains("ffd_y[4]") && e.contains("7.5") && e.contains("[0.3, 2]"), "{e}");

        let mut g = Genome::sample(Kind::Walking, 3);
        g.scale = f32::NAN;
        assert!(g.validate().unwrap_err().to_string().contains("`scale`"));

        let mut g = Genome::sample(Kind::Walking, 3);
        g.bodies[2] = g.bodies[0];
        assert!(matches!(g.validate(), Err(GenomeError::DuplicateBody(_))));

        let mut g = Genome::sample(Kind::Walking, 3);
        g.weights = [0.5, 0.5, 0.5];
        assert!(g.validate().unwrap_err().to_string().contains("`weights`"));

        let mut g = Genome::sample(Kind::Walking, 3);
        g.stripes = 9;
        assert!(g.validate().unwrap_err().to_string().contains("`stripes`"));
    }

    #[test]
    fn bad_json_is_an_error_not_a_panic() {
        assert!(matches!(Genome::from_json("{"), Err(GenomeError::Json { .. })));
        assert!(matches!(Genome::from_json("{\"kind\": \"walking\"}"), Err(GenomeError::MissingField { .. })));
        let mut v: serde_json::Value = serde_json::from_str(&Genome::sample(Kind::Swimming, 1).to_json()).unwrap();
        v["kind"] = "crawling".into();
        let e = Genome::from_json(&v.to_string()).unwrap_err();
        assert!(matches!(&e, GenomeError::Json { field, .. } if field == "kind"), "{e}");
        // Trailing text after the genome is refused, as serde_json::from_str does.
        let text = Genome::sample(Kind::Swimming, 1).to_json() + " x";
        assert!(matches!(Genome::from_json(&text), Err(GenomeError::Json { .. })));
    }

    /// The sample walker's JSON as a value, to edit.
    fn walker_value() -> serde_json::Value {
        serde_json::from_str(&Genome::sample(Kind::Walking, 7).to_json()).unwrap()
    }

    fn error_of(v: &serde_json::Value) -> String {
        let text = serde_json::to_string_pretty(v).unwrap();
        let e = Genome::from_json(&text).unwrap_err().to_string();
        // The value reader gives the same field and reason, without a position.
        let ev = Genome::from_json_value(v).unwrap_err().to_string();
        assert!(!ev.contains("line "), "{ev}");
        assert!(!e.contains('\n') && e.len() < 500, "{e}");
        e
    }

    #[test]
    fn unknown_fields_are_refused_by_path() {
        let mut v = walker_value();
        v["scael"] = 1.9.into();
        let e = error_of(&v);
        assert!(e.contains("`scael` is unknown") && e.contains("did you mean `scale`"), "{e}");

        for (at, key) in [
            ("/limbs/walking/legs", "knee_dir"),
            ("/limbs/walking", "arm"),
            ("/palette", "stripe"),
            ("/limbs", "wings"),
        ] {
            let mut v = walker_value();
            v.pointer_mut(at).unwrap()[key] = 1.into();
            let want = format!("{}.{key}", at[1..].replace('/', "."));
            let e = error_of(&v);
            assert!(e.contains(&format!("genome field `{want}` is unknown")), "{at} {key}: {e}");
            assert!(!e.contains("expected value"), "{e}");
        }

        // Two plans: the second is named.
        let mut v = walker_value();
        let swim: serde_json::Value = serde_json::from_str(&Genome::sample(Kind::Swimming, 5).to_json()).unwrap();
        v["limbs"]["swimming"] = swim["limbs"]["swimming"].clone();
        let e = error_of(&v);
        assert!(e.contains("at `limbs`") && e.contains("second limb plan `walking`"), "{e}");

        let mut v: serde_json::Value = serde_json::from_str(&Genome::sample(Kind::Swimming, 5).to_json()).unwrap();
        v["limbs"]["swimming"]["tail"]["size"] = 1.into();
        assert!(error_of(&v).contains("`limbs.swimming.tail.size` is unknown"));
        let mut v: serde_json::Value = serde_json::from_str(&Genome::sample(Kind::Flying, 5).to_json()).unwrap();
        v["limbs"]["flying"]["legs"]["reech"] = 0.8.into();
        let e = error_of(&v);
        assert!(e.contains("`limbs.flying.legs.reech` is unknown (did you mean `reach`?)"), "{e}");
    }

    #[test]
    fn json_errors_name_the_field_path() {
        // A NaN token where a number belongs: invalid JSON, but the path says where.
        let text = Genome::sample(Kind::Walking, 7).to_json();
        let i = text.find("\"reach\": ").unwrap() + "\"reach\": ".len();
        let j = i + text[i..].find(',').unwrap();
        let nan = format!("{}NaN{}", &text[..i], &text[j..]);
        let e = Genome::from_json(&nan).unwrap_err().to_string();
        assert!(e.contains("`limbs.walking.legs.reach`") && e.contains("line "), "{e}");
        assert!(e.contains("found `NaN` (not a JSON number)"), "{e}");

        let mut v = walker_value();
        v["limbs"]["walking"]["legs"].as_object_mut().unwrap().remove("reach");
        let e = error_of(&v);
        assert!(e.contains("genome field `limbs.walking.legs.reach` is missing"), "{e}");

        let mut v = walker_value();
        v["ffd_x"][3] = "wide".into();
        let e = error_of(&v);
        assert!(e.contains("`ffd_x[3]`") && e.contains("invalid type"), "{e}");

        let mut v = walker_value();
        v.as_object_mut().unwrap().remove("version");
        assert!(error_of(&v).contains("genome field `version` is missing"));
    }

    #[test]
    fn errors_never_echo_the_input_whole() {
        let huge = "x".repeat(1 << 20);
        let mut v = walker_value();
        v["scale"] = huge.clone().into();
        let e = error_of(&v);
        assert!(e.contains("`scale`") && e.contains("xxxx…"), "{e}");
        // An unknown key, a bad kind and a bad enum value, each a megabyte long.
        let mut v = walker_value();
        v[huge.as_str()] = 1.into();
        assert!(error_of(&v).contains("xxx…` is unknown"));
        let mut v = walker_value();
        v["kind"] = huge.clone().into();
        error_of(&v);
        let mut v = walker_value();
        v["limbs"]["walking"]["legs"]["knee"] = format!("{huge}\n\u{7}").into();
        error_of(&v);
        let e = huge.parse::<Kind>().unwrap_err().to_string();
        assert!(e.len() < 200, "{e}");
        // Control characters are escaped, and count as what they print.
        let e = "\u{1}".repeat(1000).parse::<Kind>().unwrap_err().to_string();
        assert!(e.starts_with("unknown kind `\\u{1}") && e.chars().count() < 120, "{e}");
    }

    #[test]
    fn gait_genes_default_for_older_files_and_are_checked() {
        let g = Genome::sample(Kind::Walking, 21);
        let mut v: serde_json::Value = serde_json::from_str(&g.to_json()).unwrap();
        v.as_object_mut().unwrap().remove("gait");
        let old = Genome::from_json(&v.to_string()).unwrap();
        assert_eq!(old.gait, GaitGenes::default());
        assert_eq!(Genome { gait: g.gait, ..old }, g, "nothing else differs");
        let mut bad = g.clone();
        bad.gait.hop = 1.5;
        assert!(bad.validate().unwrap_err().to_string().contains("`gait.hop`"));
        // The gait genes are drawn from their own stream: they vary over seeds.
        let hops: Vec<f32> = (0..50).map(|s| Genome::sample(Kind::Walking, s).gait.hop).collect();
        assert!(hops.iter().any(|&h| h < 0.3) && hops.iter().any(|&h| h > 0.7));
    }

    #[test]
    fn digitigrade_defaults_to_plantigrade_for_older_files_and_is_checked() {
        // Seed 4 is digitigrade.
        let g = Genome::sample(Kind::Walking, 4);
        let Limbs::Walking(w) = g.limbs else { panic!("a walker") };
        assert!(w.legs.digitigrade > 0.0);
        let mut v: serde_json::Value = serde_json::from_str(&g.to_json()).unwrap();
        v["limbs"]["walking"]["legs"].as_object_mut().unwrap().remove("digitigrade");
        let old = Genome::from_json(&v.to_string()).unwrap();
        let Limbs::Walking(o) = old.limbs else { panic!("a walker") };
        assert_eq!(o.legs.digitigrade, 0.0);
        let mut bad = g.clone();
        if let Limbs::Walking(b) = &mut bad.limbs {
            b.legs.digitigrade = 0.5;
        }
        assert!(bad.validate().unwrap_err().to_string().contains("`limbs.walking.legs.digitigrade`"));
        // About `DIGITIGRADE_ODDS` of walkers with forward knees stand on their toes, each
        // within the sampled range; none with other knees.
        let legs: Vec<_> = (0..600)
            .map(|s| match Genome::sample(Kind::Walking, s).limbs {
                Limbs::Walking(w) => w.legs,
                _ => unreachable!(),
            })
            .collect();
        let (sprawl, upright): (Vec<&crate::limb_genes::LegGenes>, Vec<_>) =
            legs.iter().partition(|l| l.knee != crate::limb_genes::Knee::Forward);
        assert!(sprawl.iter().all(|l| l.digitigrade == 0.0));
        let share = upright.iter().filter(|l| l.digitigrade > 0.0).count() as f32 / upright.len() as f32;
        assert!((share - crate::limb_genes::DIGITIGRADE_ODDS).abs() < 0.08, "{share}");
        let (lo, hi) = crate::gene_spec::DIGITIGRADE_HEIGHT;
        assert!(legs.iter().all(|l| l.digitigrade == 0.0 || (lo..=hi).contains(&l.digitigrade)));
    }

    #[test]
    fn kind_parses_from_names() {
        for k in Kind::ALL {
            assert_eq!(k.name().parse::<Kind>().unwrap(), k);
        }
        assert!("rolling".parse::<Kind>().is_err());
    }
}
