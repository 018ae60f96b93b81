//! Floor plans: the layout file format, the occupancy grid built from it,
//! doorways, ray casting and disc collision.
//!
//! # File format
//!
//! A layout is a TOML file holding an ASCII floor plan at a fixed cell size:
//!
//! ```toml
//! name = "8 rooms"
//! cell = 0.5          # metres per character
//! plan = '''
//! ##########
//! #SS...D..#
//! ##########
//! '''
//! ```
//!
//! One character per cell: `#` wall, `.` floor, `D` doorway (floor that the
//! laser reports as an `Opening` track; each straight run of `D` between two
//! walls is one doorway), `S` start zone (floor where generated scenarios put
//! the robots), a space is outside the building. Rows may differ in length
//! (missing cells are outside). The floor must be enclosed by walls and there
//! must be a start zone. Row 0 of the plan is the north edge; the world's
//! origin is the plan's south-west corner, x east, y north, in metres.
//!
//! Sizes are bounded so that nothing derived from a layout can grow without
//! limit: `cell` is between [`MIN_CELL`] (5 cm) and [`MAX_CELL`] (5 m), the
//! plan has at most [`MAX_CELLS`] cells and is at most [`MAX_SIDE`] (1 km) in
//! each direction, so the world is at most 1 km². What the simulator lays
//! over the world grows with these: the start lattice (0.75 m apart, at most
//! 1.8 M points to look at), the buckets of robots, targets and doorways (2 m
//! and more a side, at most 250 000 each), and the cells a disc collision
//! looks at (at most 16 x 16, at 5 cm a cell).
//!
//! Walls are the cells themselves: every wall face lies on a cell boundary, so
//! a ray walked cell by cell through the grid (DDA) finds the exact hit, and a
//! disc collides exactly when a wall cell's square comes closer than its
//! radius. The cost of both depends on the distance covered, not on how many
//! walls the building has.

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;

use crate::error::{SimError, char_span};
use crate::geometry::{Point, Vec2};

/// The largest plan accepted, in cells, against accidental huge allocations.
pub const MAX_CELLS: usize = 4_000_000;
/// The smallest `cell` accepted, m: a disc collision looks at every cell
/// under the disc's bounding square, about (0.7 m / cell)² of them.
pub const MIN_CELL: f64 = 0.05;
/// The largest `cell` accepted, m.
pub const MAX_CELL: f64 = 5.0;
/// The longest side of a plan accepted, m: the grids laid over the world
/// (the start lattice, the buckets) grow with its area.
pub const MAX_SIDE: f64 = 1000.0;

/// What one cell of the plan is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellKind {
    Outside,
    Wall,
    Floor,
    /// Floor in the doorway with this index in [`Layout::openings`].
    Door(u16),
    /// Floor in the start zone.
    Start,
}

impl CellKind {
    /// Whether robots and rays stop at this cell.
    pub fn is_solid(self) -> bool {
        matches!(self, CellKind::Outside | CellKind::Wall)
    }
}

/// A doorway: a straight gap in a wall that the laser reports as an `Opening`.
#[derive(Clone, Debug, PartialEq)]
pub struct Opening {
    /// The middle of the doorway.
    pub center: Point,
    /// A unit vector across the doorway, the direction one passes through it.
    pub axis: Vec2,
    /// The clear width between the two wall ends, in metres.
    pub width: f64,
}

/// A floor plan, ready for ray casting and collision tests.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub name: String,
    /// The side of a cell, in metres.
    pub cell: f64,
    /// Width of the plan in cells.
    pub cols: usize,
    /// Height of the plan in cells.
    pub rows: usize,
    /// Cell kinds, row by row from the south edge: index `j * cols + i` is
    /// column `i` (from the west) of row `j` (from the south).
    cells: Vec<CellKind>,
    /// 1 for a solid cell, 0 for floor: what the ray walk reads.
    solid: Vec<u8>,
    pub openings: Vec<Opening>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutFile {
    name: String,
    cell: toml::Spanned<f64>,
    plan: toml::Spanned<String>,
}

/// Reads and checks a layout file.
pub fn load_layout(path: impl AsRef<Path>) -> Result<Layout, SimError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SimError::new(&file, format!("cannot read the layout: {e}")))?;
    parse_layout(&file, &text)
}

/// Parses and checks the text of a layout file; `file` names it in errors.
pub fn parse_layout(file: &str, text: &str) -> Result<Layout, SimError> {
    parse_layout_places(file, text).map(|(layout, _)| layout)
}

/// Where the parts of a layout are in its file, for errors found later (for
/// example when a scenario is generated on it): byte ranges of the text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LayoutPlaces {
    /// The value of `cell`.
    pub cell: Range<usize>,
    /// The value of `plan`, quotes included.
    pub plan: Range<usize>,
    /// The start zone: each run of `S` on a line of the plan, in file order
    /// (where the plan has escapes, the start of the plan string).
    pub start: Vec<Range<usize>>,
}

/// [`parse_layout`], and where the layout's parts are in `text`.
pub fn parse_layout_places(file: &str, text: &str) -> Result<(Layout, LayoutPlaces), SimError> {
    let raw: LayoutFile = toml::from_str(text).map_err(|e| SimError::toml(file, text, &e))?;
    let cell = *raw.cell.get_ref();
    if !(MIN_CELL..=MAX_CELL).contains(&cell) {
        return Err(SimError::at(
            file,
            text,
            raw.cell.span(),
            format!("`cell` must be between {MIN_CELL} and {MAX_CELL} metres"),
        ));
    }
    let plan = PlanText::new(text, &raw.plan);
    let (layout, start) = Layout::from_plan(raw.name, cell, &plan).map_err(|(at, msg)| {
        let mut e = SimError::at_char(file, text, at[0], msg);
        e.also = at[1..].iter().map(|&a| char_span(text, a)).collect();
        e
    })?;
    let (w, h) = layout.size();
    if w > MAX_SIDE || h > MAX_SIDE {
        let mut e = SimError::at(
            file,
            text,
            raw.cell.span(),
            format!(
                "the plan is {w} m x {h} m ({} x {} cells of {cell} m): at most {MAX_SIDE} m a side",
                layout.cols, layout.rows
            ),
        );
        e.also = Box::new([char_span(text, plan.offset(0))]);
        return Err(e);
    }
    let mut runs: Vec<Range<usize>> = Vec::new();
    for (a, b) in start {
        let (a, b) = (plan.offset(a), plan.offset(b));
        let span = a..char_span(text, b).end;
        if runs.last() != Some(&span) {
            runs.push(span);
        }
    }
    let places = LayoutPlaces {
        cell: raw.cell.span(),
        plan: raw.plan.span(),
        start: runs,
    };
    Ok((layout, places))
}

/// The plan string with a way back to byte offsets in the file, for errors.
struct PlanText<'a> {
    text: &'a str,
    /// The file offset of the plan's first character, when the string's raw
    /// text is its value (no escapes); otherwise the offset of the string.
    origin: usize,
    exact: bool,
}

impl<'a> PlanText<'a> {
    fn new(source: &str, plan: &'a toml::Spanned<String>) -> Self {
        let span = plan.span();
        let raw = &source[span.clone()];
        let mut start = span.start;
        if raw.starts_with("'''") || raw.starts_with("\"\"\"") {
            start += 3;
            if source[start..].starts_with("\r\n") {
                start += 2;
            } else if source[start..].starts_with('\n') {
                start += 1;
            }
        } else {
            start += 1;
        }
        let text = plan.get_ref().as_str();
        let exact = source.get(start..start + text.len()) == Some(text);
        PlanText {
            text,
            origin: if exact { start } else { span.start },
            exact,
        }
    }

    /// The file offset of plan offset `at`.
    fn offset(&self, at: usize) -> usize {
        if self.exact {
            self.origin + at
        } else {
            self.origin
        }
    }
}

impl Layout {
    /// The bytes that decide how the layout simulates (cell size and every
    /// cell's kind; not the name), appended to `out`: for fingerprints.
    pub fn digest_into(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.cell.to_bits().to_le_bytes());
        out.extend_from_slice(&(self.cols as u64).to_le_bytes());
        out.extend_from_slice(&(self.rows as u64).to_le_bytes());
        for c in &self.cells {
            let code: u32 = match c {
                CellKind::Outside => 0,
                CellKind::Wall => 1,
                CellKind::Floor => 2,
                CellKind::Start => 3,
                CellKind::Door(k) => 4 + u32::from(*k),
            };
            out.extend_from_slice(&code.to_le_bytes());
        }
    }

    /// The layout of a plan and the plan offsets of the first and last `S`
    /// of each run of them on a line, in plan order; or the error with the
    /// plan offsets of every character at fault (at least one).
    #[allow(clippy::type_complexity)]
    fn from_plan(
        name: String,
        cell: f64,
        plan: &PlanText,
    ) -> Result<(Layout, Vec<(usize, usize)>), (Vec<usize>, String)> {
        // Each plan line with the plan offset of every cell's character.
        let mut lines: Vec<Vec<(char, usize)>> = Vec::new();
        let mut offset = 0;
        for line in plan.text.split('\n') {
            let body = line.strip_suffix('\r').unwrap_or(line);
            lines.push(body.char_indices().map(|(i, c)| (c, offset + i)).collect());
            offset += line.len() + 1;
        }
        while lines.last().is_some_and(|l| l.is_empty()) {
            lines.pop();
        }
        let rows = lines.len();
        let cols = lines.iter().map(Vec::len).max().unwrap_or(0);
        let at_end = plan.offset(0);
        if rows == 0 || cols == 0 {
            return Err((vec![at_end], "the plan is empty".into()));
        }
        if rows * cols > MAX_CELLS {
            return Err((
                vec![at_end],
                format!("the plan has {rows} x {cols} cells, more than {MAX_CELLS}"),
            ));
        }
        let mut cells = vec![CellKind::Outside; rows * cols];
        // The file offset of every cell, for errors found after the scan.
        let mut where_ = vec![at_end; rows * cols];
        // Every unknown character, and the distinct ones in order.
        let (mut unknown, mut chars) = (Vec::new(), Vec::new());
        let mut start_runs: Vec<(usize, usize)> = Vec::new();
        for (r, line) in lines.iter().enumerate() {
            let j = rows - 1 - r;
            for (i, &(c, at)) in line.iter().enumerate() {
                if c == 'S' {
                    match start_runs.last_mut() {
                        Some((_, last)) if i > 0 && line[i - 1] == ('S', *last) => *last = at,
                        _ => start_runs.push((at, at)),
                    }
                }
                let kind = match c {
                    '#' => CellKind::Wall,
                    '.' => CellKind::Floor,
                    'D' => CellKind::Door(u16::MAX),
                    'S' => CellKind::Start,
                    ' ' => CellKind::Outside,
                    other => {
                        unknown.push(plan.offset(at));
                        if !chars.contains(&other) {
                            chars.push(other);
                        }
                        CellKind::Outside
                    }
                };
                cells[j * cols + i] = kind;
                where_[j * cols + i] = plan.offset(at);
            }
        }
        if !unknown.is_empty() {
            let chars: Vec<String> = chars.iter().map(|c| format!("{c:?}")).collect();
            let s = if chars.len() == 1 { "" } else { "s" };
            return Err((
                unknown,
                format!(
                    "unknown plan character{s} {}: use `#` wall, `.` floor, `D` doorway, `S` start, space outside",
                    chars.join(", ")
                ),
            ));
        }
        let kind = |i: isize, j: isize| -> CellKind {
            if i < 0 || j < 0 || i >= cols as isize || j >= rows as isize {
                CellKind::Outside
            } else {
                cells[j as usize * cols + i as usize]
            }
        };
        // The floor must be enclosed: no floor cell touches the outside, not
        // even at a corner.
        let mut open = Vec::new();
        for j in 0..rows as isize {
            for i in 0..cols as isize {
                if kind(i, j).is_solid() {
                    continue;
                }
                for (di, dj) in [
                    (-1, -1),
                    (0, -1),
                    (1, -1),
                    (-1, 0),
                    (1, 0),
                    (-1, 1),
                    (0, 1),
                    (1, 1),
                ] {
                    if kind(i + di, j + dj) == CellKind::Outside {
                        open.push(where_[j as usize * cols + i as usize]);
                        break;
                    }
                }
            }
        }
        if !open.is_empty() {
            open.sort_unstable();
            return Err((
                open,
                "floor open to the outside: enclose the building with `#` walls".into(),
            ));
        }
        if !cells.contains(&CellKind::Start) {
            return Err((
                vec![at_end],
                "the plan has no start zone: mark some floor cells with `S`".into(),
            ));
        }
        let openings = find_openings(&mut cells, cols, rows, cell)
            .map_err(|(idx, msg)| (vec![where_[idx]], msg))?;
        let solid = cells.iter().map(|c| u8::from(c.is_solid())).collect();
        let layout = Layout {
            name,
            cell,
            cols,
            rows,
            cells,
            solid,
            openings,
        };
        Ok((layout, start_runs))
    }

    /// The kind of cell `(i, j)`; outside the plan is outside.
    pub fn cell_kind(&self, i: isize, j: isize) -> CellKind {
        if i < 0 || j < 0 || i >= self.cols as isize || j >= self.rows as isize {
            CellKind::Outside
        } else {
            self.cells[j as usize * self.cols + i as usize]
        }
    }

    /// The cell containing `p`.
    pub fn cell_of(&self, p: Point) -> (isize, isize) {
        (floor_index(p.x / self.cell), floor_index(p.y / self.cell))
    }

    /// The centre of cell `(i, j)`.
    pub fn cell_center(&self, i: usize, j: usize) -> Point {
        Point::new((i as f64 + 0.5) * self.cell, (j as f64 + 0.5) * self.cell)
    }

    fn solid_at(&self, i: isize, j: isize) -> bool {
        if i < 0 || j < 0 || i >= self.cols as isize || j >= self.rows as isize {
            true
        } else {
            self.solid[j as usize * self.cols + i as usize] != 0
        }
    }

    /// The footprint of the building (every cell that is not outside), m².
    pub fn area(&self) -> f64 {
        self.cells
            .iter()
            .filter(|&&c| c != CellKind::Outside)
            .count() as f64
            * self.cell
            * self.cell
    }

    /// Width and height of the plan, in metres.
    pub fn size(&self) -> (f64, f64) {
        (self.cols as f64 * self.cell, self.rows as f64 * self.cell)
    }

    /// Walks the ray from `origin` along the unit vector `dir` for at most
    /// `max` metres. Returns the distance to the first wall face and that
    /// face's outward normal, or `None` if nothing is hit. A ray starting in
    /// a wall hits it at distance 0.
    pub fn cast(&self, origin: Point, dir: Vec2, max: f64) -> Option<(f64, Vec2)> {
        let inv = self.cell.recip();
        let (ox, oy) = (origin.x * inv, origin.y * inv);
        let (i, j) = (floor_index(ox), floor_index(oy));
        if self.solid_at(i, j) {
            return Some((0.0, -dir));
        }
        // The start cell is floor, and floor never touches the plan's edge
        // (the loader checks that it is enclosed), so walking from floor to
        // a neighbouring cell stays inside the plan until it meets a wall:
        // only the flat cell index needs walking.
        let cols = self.cols as isize;
        let mut at = j * cols + i;
        let (step_i, step_j) = (
            if dir.x > 0.0 { 1 } else { -1 },
            if dir.y > 0.0 { 1 } else { -1 },
        );
        // Distance (in cells) along the ray between vertical / horizontal
        // grid lines (dx, dy), and to the next of each (tx, ty).
        let (dx, dy) = (dir.x.recip().abs(), dir.y.recip().abs());
        let next = |o: f64, c: isize, d: f64, step: f64| {
            if d > 0.0 {
                (c as f64 + 1.0 - o) * step
            } else if d < 0.0 {
                (o - c as f64) * step
            } else {
                f64::INFINITY
            }
        };
        let mut tx = next(ox, i, dir.x, dx);
        let mut ty = next(oy, j, dir.y, dy);
        let limit = max * inv;
        loop {
            if tx < ty {
                if tx > limit {
                    return None;
                }
                at += step_i;
                if self.solid[at as usize] != 0 {
                    return Some((tx * self.cell, Vec2::new(-step_i as f64, 0.0)));
                }
                tx += dx;
            } else {
                if ty > limit {
                    return None;
                }
                at += step_j * cols;
                if self.solid[at as usize] != 0 {
                    return Some((ty * self.cell, Vec2::new(0.0, -step_j as f64)));
                }
                ty += dy;
            }
        }
    }

    /// Whether the straight line from `a` to `b` crosses no wall.
    pub fn line_of_sight(&self, a: Point, b: Point) -> bool {
        let d = b - a;
        let len = d.norm();
        if len == 0.0 {
            return !self.solid_at(self.cell_of(a).0, self.cell_of(a).1);
        }
        self.cast(a, d / len, len).is_none()
    }

    /// Whether a disc of radius `r` centred at `c` overlaps a wall (or the
    /// outside).
    pub fn disc_hits_wall(&self, c: Point, r: f64) -> bool {
        let inv = self.cell.recip();
        let (i0, i1) = (floor_index((c.x - r) * inv), floor_index((c.x + r) * inv));
        let (j0, j1) = (floor_index((c.y - r) * inv), floor_index((c.y + r) * inv));
        for j in j0..=j1 {
            for i in i0..=i1 {
                if !self.solid_at(i, j) {
                    continue;
                }
                let (x0, y0) = (i as f64 * self.cell, j as f64 * self.cell);
                let nx = c.x.clamp(x0, x0 + self.cell);
                let ny = c.y.clamp(y0, y0 + self.cell);
                if (c.x - nx).powi(2) + (c.y - ny).powi(2) < r * r {
                    return true;
                }
            }
        }
        false
    }

    /// Every cell of the given kind, as `(column, row from the south)`.
    pub fn cells_where<'a>(
        &'a self,
        pred: impl Fn(CellKind) -> bool + 'a,
    ) -> impl Iterator<Item = (usize, usize)> + 'a {
        (0..self.rows)
            .flat_map(move |j| (0..self.cols).map(move |i| (i, j)))
            .filter(move |&(i, j)| pred(self.cells[j * self.cols + i]))
    }
}

/// `x.floor() as isize`, without a call into libm on targets lacking a
/// rounding instruction (the ray walk's hot path).
#[inline]
fn floor_index(x: f64) -> isize {
    let t = x as isize;
    if (t as f64) > x { t - 1 } else { t }
}

/// Groups the `D` cells into straight doorways between two walls, numbers
/// them in reading order and writes their index into the cells.
fn find_openings(
    cells: &mut [CellKind],
    cols: usize,
    rows: usize,
    cell: f64,
) -> Result<Vec<Opening>, (usize, String)> {
    let is_door = |c: CellKind| matches!(c, CellKind::Door(_));
    let wall = |cells: &[CellKind], i: isize, j: isize| {
        i < 0
            || j < 0
            || i >= cols as isize
            || j >= rows as isize
            || cells[j as usize * cols + i as usize].is_solid()
    };
    let mut openings = Vec::new();
    // Reading order: from the north row down, west to east.
    for j in (0..rows).rev() {
        for i in 0..cols {
            if cells[j * cols + i] != CellKind::Door(u16::MAX) {
                continue;
            }
            let bad =
                "a doorway must be a straight run of `D` one cell thick, with a wall at each end";
            // The run goes east if the next cell east is a door, else south.
            let east = i + 1 < cols && is_door(cells[j * cols + i + 1]);
            let (di, dj): (isize, isize) = if east { (1, 0) } else { (0, -1) };
            let mut n = 0;
            let (mut ci, mut cj) = (i as isize, j as isize);
            while ci < cols as isize && cj >= 0 && is_door(cells[cj as usize * cols + ci as usize])
            {
                n += 1;
                ci += di;
                cj += dj;
            }
            // A single cell may be a doorway in either direction.
            let horizontal_run = if n == 1 {
                wall(cells, i as isize - 1, j as isize) && wall(cells, i as isize + 1, j as isize)
            } else {
                east
            };
            let (di, dj) = if horizontal_run { (1, 0) } else { (0, -1) };
            let (ei, ej) = (i as isize + di * n as isize, j as isize + dj * n as isize);
            if !wall(cells, i as isize - di, j as isize - dj) || !wall(cells, ei, ej) {
                return Err((j * cols + i, bad.into()));
            }
            let index = openings.len();
            if index >= u16::MAX as usize {
                return Err((j * cols + i, "too many doorways".into()));
            }
            for k in 0..n as isize {
                let (ci, cj) = (
                    (i as isize + di * k) as usize,
                    (j as isize + dj * k) as usize,
                );
                // Cells beside the run must not be doors: one cell thick.
                for (si, sj) in [(dj, di), (-dj, -di)] {
                    let (ni, nj) = (ci as isize + si, cj as isize + sj);
                    if ni >= 0
                        && nj >= 0
                        && ni < cols as isize
                        && nj < rows as isize
                        && is_door(cells[nj as usize * cols + ni as usize])
                    {
                        return Err((nj as usize * cols + ni as usize, bad.into()));
                    }
                }
                cells[cj * cols + ci] = CellKind::Door(index as u16);
            }
            let first = Point::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
            let last = Point::new(
                (i as f64 + di as f64 * (n - 1) as f64 + 0.5) * cell,
                (j as f64 + dj as f64 * (n - 1) as f64 + 0.5) * cell,
            );
            openings.push(Opening {
                center: nalgebra::center(&first, &last),
                axis: if horizontal_run {
                    Vec2::new(0.0, 1.0)
                } else {
                    Vec2::new(1.0, 0.0)
                },
                width: n as f64 * cell,
            });
        }
    }
    Ok(openings)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROOM: &str = "name = \"two rooms\"\ncell = 0.5\nplan = '''\n#########\n#SS.#...#\n#...D...#\n#...D...#\n#########\n'''\n";

    fn room() -> Layout {
        parse_layout("room.toml", ROOM).unwrap()
    }

    #[test]
    fn the_plan_becomes_cells_doorways_and_an_area() {
        let l = room();
        assert_eq!((l.cols, l.rows), (9, 5));
        assert_eq!(l.area(), 9.0 * 5.0 * 0.25);
        assert_eq!(l.openings.len(), 1);
        let o = &l.openings[0];
        // Rows 2 and 3 of the plan are rows 2 and 1 from the south.
        assert_eq!(o.center, Point::new(2.25, 1.0));
        assert_eq!(o.axis, Vec2::new(1.0, 0.0));
        assert_eq!(o.width, 1.0);
        assert_eq!(l.cell_kind(4, 2), CellKind::Door(0));
        assert_eq!(l.cell_kind(1, 3), CellKind::Start);
        assert_eq!(l.cell_kind(4, 3), CellKind::Wall);
    }

    #[test]
    fn rays_stop_at_the_first_wall_face() {
        let l = room();
        // From (1.0, 1.0) east: the door cells are floor, the east wall's
        // face is at x = 4.0.
        let (d, n) = l
            .cast(Point::new(1.0, 1.0), Vec2::new(1.0, 0.0), 10.0)
            .unwrap();
        assert!((d - 3.0).abs() < 1e-12);
        assert_eq!(n, Vec2::new(-1.0, 0.0));
        // North from (1.0, 1.6): the north wall's face is at y = 2.0.
        let (d, n) = l
            .cast(Point::new(1.0, 1.6), Vec2::new(0.0, 1.0), 10.0)
            .unwrap();
        assert!((d - 0.4).abs() < 1e-12);
        assert_eq!(n, Vec2::new(0.0, -1.0));
        // Too short to reach it.
        assert_eq!(l.cast(Point::new(1.0, 1.6), Vec2::new(0.0, 1.0), 0.3), None);
        // Diagonal from (1, 1) to the north-east: through floor cells (2, 2),
        // (2, 3) and (3, 3), into the north wall at its corner (2.0, 2.0).
        let dir = Vec2::new(1.0, 1.0).normalize();
        let (d, _) = l.cast(Point::new(1.0, 1.0), dir, 10.0).unwrap();
        assert!((d - 2f64.sqrt()).abs() < 1e-9, "{d}");
    }

    #[test]
    fn line_of_sight_is_blocked_by_walls_only() {
        let l = room();
        assert!(l.line_of_sight(Point::new(1.0, 1.0), Point::new(3.0, 0.8)));
        assert!(
            !l.line_of_sight(Point::new(1.0, 1.8), Point::new(3.0, 1.8)),
            "the wall beside the door"
        );
        assert!(l.line_of_sight(Point::new(1.0, 1.0), Point::new(1.0, 1.0)));
    }

    #[test]
    fn discs_collide_with_wall_squares_exactly() {
        let l = room();
        // The west wall's face is at x = 0.5.
        assert!(!l.disc_hits_wall(Point::new(0.81, 1.0), 0.3));
        assert!(l.disc_hits_wall(Point::new(0.79, 1.0), 0.3));
        // Near the corner of the wall beside the door, (2.0, 1.5).
        let c = Point::new(2.0 - 0.2, 1.5 - 0.2);
        assert!(l.disc_hits_wall(c, 0.3)); // 0.283 from the corner
        assert!(!l.disc_hits_wall(c, 0.28));
    }

    fn err(text: &str) -> String {
        parse_layout("bad.toml", text).unwrap_err().to_string()
    }

    #[test]
    fn bad_plans_get_located_errors() {
        let wrap = |plan: &str| format!("name = \"x\"\ncell = 0.5\nplan = '''\n{plan}'''\n");
        assert_eq!(
            err(&wrap("#####\n#S.x#\n#####\n")),
            "bad.toml:5:4: unknown plan character 'x': use `#` wall, `.` floor, `D` doorway, `S` start, space outside"
        );
        assert_eq!(
            err(&wrap("#####\n#S...\n#####\n")),
            "bad.toml:5:5: floor open to the outside: enclose the building with `#` walls"
        );
        assert_eq!(
            err(&wrap("#####\n#...#\n#####\n")),
            "bad.toml:4:1: the plan has no start zone: mark some floor cells with `S`"
        );
        assert_eq!(
            err(&wrap("#####\n#SD.#\n#...#\n#####\n")),
            "bad.toml:5:3: a doorway must be a straight run of `D` one cell thick, with a wall at each end"
        );
        assert_eq!(
            err(&wrap("######\n#S#DD#\n#.#DD#\n######\n")),
            "bad.toml:6:4: a doorway must be a straight run of `D` one cell thick, with a wall at each end"
        );
        assert_eq!(
            err("name = \"x\"\ncell = -1\nplan = '''\n#\n'''\n"),
            "bad.toml:2:8: `cell` must be between 0.05 and 5 metres"
        );
        assert!(
            err("name = \"x\"\ncell = 0.5\n").starts_with("bad.toml:1:1: missing field `plan`"),
            "{}",
            err("name = \"x\"\ncell = 0.5\n")
        );
        assert!(err("name = \"x\"\ncell = 0.5\nplan = 3\n").starts_with("bad.toml:3:8:"));
        assert_eq!(err(&wrap("")), "bad.toml:4:1: the plan is empty");
    }

    #[test]
    fn every_place_at_fault_is_named_at_once() {
        let text = "name = \"x\"\ncell = 0.5\nplan = '''\n######\n#S?.x#\n#..?.#\n######\n'''\n";
        let e = parse_layout("bad.toml", text).unwrap_err();
        assert!(
            e.message.starts_with("unknown plan characters '?', 'x': "),
            "{e}"
        );
        let at = |s: &std::ops::Range<usize>| &text[s.clone()];
        assert_eq!(at(e.span.as_ref().unwrap()), "?");
        assert_eq!(e.also.iter().map(at).collect::<Vec<_>>(), ["x", "?"]);
        assert_eq!(e.also[0].start, e.span.unwrap().start + 2);
        // Two gaps in the wall: each floor cell beside one is named.
        let text = "name = \"x\"\ncell = 0.5\nplan = '''\n#####\n#S..\n#...#\n##.##\n'''\n";
        let e = parse_layout("bad.toml", text).unwrap_err();
        assert_eq!(e.location, Some((5, 4)), "{e}");
        let lines: Vec<usize> = e
            .also
            .iter()
            .map(|s| text[..s.start].lines().count())
            .collect();
        assert_eq!(lines, [6, 7], "{e}");
    }

    #[test]
    fn crlf_files_load_with_the_same_plan() {
        let crlf = ROOM.replace('\n', "\r\n");
        assert_eq!(parse_layout("room.toml", &crlf).unwrap(), room());
        let bad = "name = \"x\"\r\ncell = 0.5\r\nplan = '''\r\n###\r\n#?#\r\n###\r\n'''\r\n";
        assert!(
            err(bad).starts_with("bad.toml:5:2: unknown plan character '?'"),
            "{}",
            err(bad)
        );
    }
}
