//! [`Session`]: the page's map, edited and planned on through one [`Planner`].

use super::results::{PlanResult, PlanView, ScenQuery};
use super::{cells_of, js_err, now_micros, page_limits};
use crate::geom::Cell;
use crate::grid::{DEFAULT_RESOLUTION_M, GridFrame, OccupancyGrid, paint};
use crate::io::{movingai, scenario, share};
use crate::plan::{PlanError, PlanOptions, Planner, PlannerConfig, Recording};
use crate::present::{self, LIGHT_PALETTE, Palette};
use crate::risk::Zone;
use crate::search;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// What a share link or scenario file brought besides the map: the page places these.
#[derive(Clone, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Restored {
    /// The start cell `[x, y]`, if the link had one.
    pub start: Option<[i32; 2]>,
    /// The goals `[[x, y], ...]` in visiting order.
    pub goals: Vec<[i32; 2]>,
    /// Canvas centre column, from the link's view, cells.
    pub center_x_cells: f64,
    /// Canvas centre row, from the link's view, cells.
    pub center_y_cells: f64,
    /// Zoom from the link's view, screen pixels per cell (0 = fit).
    pub zoom: f64,
    /// Why the link's settings were not usable (the defaults were taken instead), if they were not.
    pub settings_note: Option<String>,
}

/// A planning session: a map, its risk view, the settings and the last plan.
#[wasm_bindgen]
pub struct Session {
    planner: Planner,
    palette: Palette,
    rgba: Vec<u8>,
    restored: Restored,
    view: PlanView,
    /// The search path the inspector measures g along (the last plan's, or a worker's).
    path: Vec<Cell>,
    live: bool,
}

fn check_page_size(width: u32, height: u32) -> Result<(), JsError> {
    page_limits().check_size(width as u64, height as u64).map_err(js_err)
}

/// The start (`[]` or `[x, y]`) and goals (flat pairs) the page sends with a link or a file,
/// checked: on the map, and no more goals than the limits allow.
fn points_of(grid: &OccupancyGrid, start: &[i32], goals: &[i32]) -> Result<(Option<Cell>, Vec<Cell>), JsError> {
    let start = match start {
        [] => None,
        [x, y] => Some(Cell::new(*x, *y)),
        _ => return Err(JsError::new(&format!("start has {} numbers; give [] or [x, y]", start.len()))),
    };
    let goals = cells_of(goals, "goals")?;
    page_limits().check_goals(goals.len()).map_err(js_err)?;
    let named = start.iter().map(|&c| ("start".to_string(), c));
    for (what, c) in named.chain(goals.iter().enumerate().map(|(i, &c)| (format!("goal G{}", i + 1), c))) {
        if !grid.in_bounds(c) {
            let (w, h) = (grid.width(), grid.height());
            return Err(JsError::new(&format!(
                "{what} {c} is outside the {w}×{h} map; pick a cell with 0 ≤ x < {w} and 0 ≤ y < {h}"
            )));
        }
    }
    Ok((start, goals))
}

/// Settings from a link or file in the one schema, read strictly: on a bad key or value the
/// defaults are taken and the note says why (the map still opens).
fn settings_or_note(v: &serde_json::Value) -> (PlannerConfig, Option<String>) {
    match PlannerConfig::from_value(v).map_err(PlanError::from).and_then(|c| c.validate().map(|()| c)) {
        Ok(c) => (c, None),
        Err(e) => (PlannerConfig::default(), Some(format!("settings ignored: {e}"))),
    }
}

impl Session {
    fn with(grid: OccupancyGrid, resolution_m: f64, cfg: PlannerConfig) -> Result<Session, JsError> {
        let frame = GridFrame::new(resolution_m, grid.height());
        let planner = Planner::new(grid, frame, cfg).map_err(js_err)?.with_limits(page_limits());
        Ok(Session {
            planner,
            palette: LIGHT_PALETTE,
            rgba: Vec::new(),
            restored: Restored::default(),
            view: PlanView::default(),
            path: Vec::new(),
            live: false,
        })
    }

    fn frame(&self) -> GridFrame {
        self.planner.frame()
    }
}

#[wasm_bindgen]
impl Session {
    /// An empty (all free) map of `width × height` cells at the default cell size; the error says
    /// when the size is refused.
    #[wasm_bindgen(constructor)]
    pub fn new(width: u32, height: u32) -> Result<Session, JsError> {
        check_page_size(width, height)?;
        let grid = OccupancyGrid::new(width, height).map_err(js_err)?;
        Session::with(grid, DEFAULT_RESOLUTION_M, PlannerConfig::default())
    }

    /// Parses MovingAI `.map` text into a new session; the error names the bad line.
    #[wasm_bindgen(js_name = fromMapText)]
    pub fn from_map_text(text: &str) -> Result<Session, JsError> {
        let grid = movingai::parse_map(text).map_err(js_err)?;
        check_page_size(grid.width(), grid.height())?;
        Session::with(grid, DEFAULT_RESOLUTION_M, PlannerConfig::default())
    }

    /// Opens a share link (`#v2=…` or an older `#v1=…`; the whole address or just the fragment)
    /// with its map, settings and cell size; [`Session::restored`] gives its start, goals and view.
    /// A damaged, truncated or newer link gives an error that says so.
    #[wasm_bindgen(js_name = fromShareLink)]
    pub fn from_share_link(link: &str) -> Result<Session, JsError> {
        let state = share::decode(link).map_err(js_err)?;
        check_page_size(state.map.width(), state.map.height())?;
        let (cfg, mut note) = settings_or_note(&state.settings);
        if !state.notes.is_empty() {
            note = Some([note.into_iter().collect::<Vec<_>>(), state.notes.clone()].concat().join("; "));
        }
        let mut s = Session::with(state.map, state.resolution_m.unwrap_or(DEFAULT_RESOLUTION_M), cfg)?;
        s.restored = Restored {
            start: state.start.map(|c| [c.x, c.y]),
            goals: state.goals.iter().map(|c| [c.x, c.y]).collect(),
            center_x_cells: state.view.center_x_cells,
            center_y_cells: state.view.center_y_cells,
            zoom: state.view.zoom,
            settings_note: note,
        };
        Ok(s)
    }

    /// Opens a scenario JSON file (map text inline, start, goals, settings, cell size) as a new
    /// session; [`Session::restored`] gives its start and goals.
    #[wasm_bindgen(js_name = fromScenarioJson)]
    pub fn from_scenario_json(text: &str, map_text: Option<String>) -> Result<Session, JsError> {
        let mut sc = scenario::parse_scenario(text).map_err(js_err)?;
        if let (scenario::MapSource::File { .. }, Some(t)) = (&sc.map, map_text) {
            sc.resolve_map(t);
        }
        let grid = sc.grid().map_err(js_err)?;
        check_page_size(grid.width(), grid.height())?;
        sc.check_points(&grid).map_err(js_err)?;
        let (cfg, settings_note) = settings_or_note(&sc.settings);
        let mut s = Session::with(grid, sc.resolution_m.unwrap_or(DEFAULT_RESOLUTION_M), cfg)?;
        s.restored = Restored {
            start: sc.start.map(|c| [c.x, c.y]),
            goals: sc.goals.iter().map(|c| [c.x, c.y]).collect(),
            settings_note,
            ..Restored::default()
        };
        Ok(s)
    }

    /// What the link or scenario this session was opened from placed: `{start, goals,
    /// centerXCells, centerYCells, zoom, settingsNote}` (empty for other sessions).
    pub fn restored(&self) -> Result<JsValue, JsError> {
        serde_wasm_bindgen::to_value(&self.restored).map_err(js_err)
    }

    /// A share link fragment `#v2=…` holding the map, `start` (`[x, y]` or empty), `goals` (flat),
    /// every setting, the cell size and the view (centre cell and zoom).
    #[wasm_bindgen(js_name = shareLink)]
    pub fn share_link(
        &self,
        start: &[i32],
        goals: &[i32],
        center_x_cells: f64,
        center_y_cells: f64,
        zoom: f64,
    ) -> Result<String, JsError> {
        let finite = |v: f64, d: f64| if v.is_finite() { v } else { d };
        let (start, goals) = points_of(self.planner.grid(), start, goals)?;
        let state = share::ShareState {
            map: self.planner.grid().clone(),
            start,
            goals,
            settings: self.planner.config().to_value(),
            resolution_m: Some(self.frame().resolution_m),
            view: share::View {
                center_x_cells: finite(center_x_cells, 0.0),
                center_y_cells: finite(center_y_cells, 0.0),
                zoom: finite(zoom, 1.0),
            },
            notes: Vec::new(),
        };
        Ok(share::encode(&state))
    }

    /// The session as a scenario JSON file (`amrplan sim` and `amrplan plan` read it): the map
    /// inline, `start` (`[x, y]` or empty), `goals` (flat), the settings and the cell size.
    #[wasm_bindgen(js_name = scenarioJson)]
    pub fn scenario_json(&self, name: &str, start: &[i32], goals: &[i32]) -> Result<String, JsError> {
        let (start, goals) = points_of(self.planner.grid(), start, goals)?;
        let sc = scenario::Scenario {
            name: name.to_string(),
            map: scenario::MapSource::Text(movingai::write_map(self.planner.grid())),
            resolution_m: Some(self.frame().resolution_m),
            start,
            goals,
            settings: self.planner.config().to_value(),
            ..scenario::Scenario::default()
        };
        Ok(sc.to_json())
    }

    /// Map width in cells.
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.planner.grid().width()
    }

    /// Map height in cells.
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.planner.grid().height()
    }

    /// Row-major obstacle flags (1 = blocked), one byte per cell.
    pub fn blocked(&self) -> Vec<u8> {
        self.planner.grid().blocked().iter().map(|&b| u8::from(b)).collect()
    }

    /// Replaces the whole map with row-major flags (non-zero = blocked), e.g. from a generator or
    /// an undo step; the error says when the length does not match the map.
    #[wasm_bindgen(js_name = setBlocked)]
    pub fn set_blocked(&mut self, flags: &[u8]) -> Result<(), JsError> {
        let grid = OccupancyGrid::from_blocked(self.width(), self.height(), flags.iter().map(|&b| b != 0).collect())
            .map_err(js_err)?;
        self.planner.replace_grid(grid);
        Ok(())
    }

    /// Whether a cell is an obstacle (cells off the map count as obstacles).
    #[wasm_bindgen(js_name = isBlocked)]
    pub fn is_blocked(&self, x: i32, y: i32) -> bool {
        self.planner.grid().is_blocked(Cell::new(x, y))
    }

    /// Sets the listed cells (flat `[x0, y0, x1, y1, ...]`) blocked or free; returns how many
    /// changed. An odd-length list or a cell off the map is an error, and then nothing is painted.
    #[wasm_bindgen(js_name = paintCells)]
    pub fn paint_cells(&mut self, flat_xy: &[i32], blocked: bool) -> Result<u32, JsError> {
        let cells = cells_of(flat_xy, "the cell list")?;
        self.planner.edit(|g| paint::cells(g, &cells, blocked)).map_err(js_err)
    }

    /// Paints a brush stroke along a polyline of cells (flat `[x0, y0, ...]`, one point is a dab)
    /// with a round brush of `radius` cells ([`paint::stroke`]); returns how many cells changed.
    #[wasm_bindgen(js_name = paintStroke)]
    pub fn paint_stroke(&mut self, flat_xy: &[i32], radius: i32, blocked: bool) -> Result<u32, JsError> {
        let points = cells_of(flat_xy, "the stroke")?;
        self.planner.edit(|g| paint::stroke(g, &points, radius, blocked)).map_err(js_err)
    }

    /// Fills the rectangle between two corner cells (inclusive, any order, clipped to the map);
    /// returns how many cells changed ([`paint::rect`]).
    #[wasm_bindgen(js_name = paintRect)]
    pub fn paint_rect(&mut self, x0: i32, y0: i32, x1: i32, y1: i32, blocked: bool) -> u32 {
        self.planner.edit(|g| paint::rect(g, Cell::new(x0, y0), Cell::new(x1, y1), blocked))
    }

    /// Frees every cell.
    pub fn clear(&mut self) {
        let (w, h) = (self.width(), self.height());
        self.planner.edit(|g| paint::rect(g, Cell::new(0, 0), Cell::new(w as i32, h as i32), false));
    }

    /// The map as MovingAI `.map` text.
    #[wasm_bindgen(js_name = mapText)]
    pub fn map_text(&self) -> String {
        movingai::write_map(self.planner.grid())
    }

    /// Replaces the settings with an object in the one schema ([`PlannerConfig`]: `risk`,
    /// `search`, `prune`, `spline`, `teb`, `stages`; missing keys take their defaults). An unknown
    /// key or a value out of range is an error that names it, and the old settings stay.
    #[wasm_bindgen(js_name = setSettings)]
    pub fn set_settings(&mut self, settings: JsValue) -> Result<(), JsError> {
        let v: serde_json::Value = serde_wasm_bindgen::from_value(settings).map_err(js_err)?;
        let cfg = PlannerConfig::from_value(&v).map_err(js_err)?;
        self.planner.set_config(cfg).map_err(js_err)
    }

    /// The current settings, complete, as a plain object in the one schema.
    pub fn settings(&self) -> Result<JsValue, JsError> {
        let ser = serde_wasm_bindgen::Serializer::json_compatible();
        self.planner.config().serialize(&ser).map_err(js_err)
    }

    /// Changes the cell size, metres per cell (rebuilds the distance field and zones).
    #[wasm_bindgen(js_name = setResolution)]
    pub fn set_resolution(&mut self, resolution_m: f64) -> Result<(), JsError> {
        self.planner.set_resolution(resolution_m).map_err(js_err)
    }

    /// The cell size, metres per cell.
    #[wasm_bindgen(getter, js_name = resolutionM)]
    pub fn resolution_m(&self) -> f64 {
        self.frame().resolution_m
    }

    /// Sets the RGBA colours of the four zones (free, outer, inner, obstacle) as 16 bytes, so the
    /// page can follow its light or dark theme. Any other length is an error and the palette stays.
    #[wasm_bindgen(js_name = setPalette)]
    pub fn set_palette(&mut self, rgba16: &[u8]) -> Result<(), JsError> {
        self.palette = present::palette_from_bytes(rgba16).ok_or_else(|| {
            JsError::new(&format!(
                "the palette has {} bytes; give 16 (RGBA of free, outer, inner, obstacle)",
                rgba16.len()
            ))
        })?;
        Ok(())
    }

    /// Renders the zones into the session's RGBA buffer, one pixel per cell, and returns its
    /// address in wasm memory (`width × height × 4` bytes) for one `putImageData`.
    #[wasm_bindgen(js_name = renderRgba)]
    pub fn render_rgba(&mut self) -> *const u8 {
        present::zone_rgba(self.planner.cost_map(), &self.palette, &mut self.rgba);
        self.rgba.as_ptr()
    }

    /// Length of the RGBA buffer written by [`Session::render_rgba`] in bytes.
    #[wasm_bindgen(js_name = rgbaLen)]
    pub fn rgba_len(&self) -> usize {
        self.rgba.len()
    }

    /// A copy of the RGBA buffer written by [`Session::render_rgba`] (for exports and tests).
    pub fn rgba(&self) -> Vec<u8> {
        self.rgba.clone()
    }

    /// The cost profile k(d) of the current settings ([`present::risk_profile`]): k in cells of
    /// path length at `samples` distances over `0..=max_cells`, or -1 inside the inner zone.
    #[wasm_bindgen(js_name = riskProfile)]
    pub fn risk_profile(&self, samples: u32, max_cells: f64) -> Result<Vec<f32>, JsError> {
        present::risk_profile(&self.planner.config().risk, self.frame().resolution_m, samples, max_cells)
            .map_err(js_err)
    }

    /// Row-major zone codes (0 free, 1 outer, 2 inner, 3 obstacle), one byte per cell.
    pub fn zones(&self) -> Vec<u8> {
        present::zone_codes(self.planner.cost_map())
    }

    /// Plans start → G1 → G2 … (`goals` flat `[x1, y1, x2, y2, ...]`) through every stage with
    /// the current settings ([`Planner::plan_timed`]). Returns [`PlanResult`]; on failure `ok` is
    /// false, `error` says why and the previous paths stay readable.
    pub fn plan(&mut self, sx: i32, sy: i32, goals: &[i32]) -> Result<JsValue, JsError> {
        let algorithm = self.planner.config().search.algorithm;
        let goals = match cells_of(goals, "the goal list") {
            Ok(g) => g,
            Err(_) => {
                let msg = format!("the goal list has {} numbers; give x, y pairs", goals.len());
                let r = PlanResult { error: Some(msg), algorithm: Some(algorithm), ..PlanResult::default() };
                return serde_wasm_bindgen::to_value(&r).map_err(js_err);
            }
        };
        let recording = if self.live { Recording::Off } else { Recording::Timeline };
        let result =
            match self.planner.plan_timed(Cell::new(sx, sy), &goals, &PlanOptions { recording }, &mut now_micros) {
                Ok(plan) => {
                    let traced =
                        recording == Recording::Timeline && self.planner.grid().len() <= Recording::MAX_TRACE_CELLS;
                    let report = plan.report(self.planner.cost_map(), self.frame());
                    self.view = PlanView::of(&plan, self.frame());
                    self.path = plan.search_cells();
                    PlanResult::of(&plan, &report, algorithm, traced)
                }
                Err(e) => PlanResult::failed(&e, algorithm),
            };
        serde_wasm_bindgen::to_value(&result).map_err(js_err)
    }

    /// Live mode, while the user drags: plans skip the timeline recordings so every frame stays
    /// fast; the page plans once more with recordings on release.
    #[wasm_bindgen(js_name = setLive)]
    pub fn set_live(&mut self, live: bool) {
        self.live = live;
    }

    /// The last successful search path over all legs as flat cells `[x0, y0, x1, y1, ...]`.
    #[wasm_bindgen(js_name = searchPath)]
    pub fn search_path(&self) -> Vec<i32> {
        self.view.search.clone()
    }

    /// The turning points of the last path as flat cells (JPS: its jump points).
    pub fn waypoints(&self) -> Vec<i32> {
        self.view.waypoints.clone()
    }

    /// The pruned path of the last plan as flat fractional cells (cell centres at +0.5).
    #[wasm_bindgen(js_name = prunedPath)]
    pub fn pruned_path(&self) -> Vec<f64> {
        self.view.pruned.clone()
    }

    /// The B-spline samples of the last plan as flat fractional cells; empty when smoothing failed.
    #[wasm_bindgen(js_name = splinePath)]
    pub fn spline_path(&self) -> Vec<f64> {
        self.view.spline.clone()
    }

    /// The TEB trajectory of the last plan, flat `[x, y, theta_rad, t_s, ...]` per pose (x, y in
    /// fractional cells). Empty without TEB.
    #[wasm_bindgen(js_name = tebPoses)]
    pub fn teb_poses(&self) -> Vec<f64> {
        self.view.teb.clone()
    }

    /// Whether the last TEB trajectory breaks a limit (the page draws it dashed and grey).
    #[wasm_bindgen(getter, js_name = tebInfeasible)]
    pub fn teb_infeasible(&self) -> bool {
        self.view.teb_infeasible
    }

    /// The band after every TEB iteration of the first leg: `[n, x0, y0, ..., n, ...]`.
    #[wasm_bindgen(js_name = tebHistory)]
    pub fn teb_history(&self) -> Vec<f64> {
        self.view.teb_history.clone()
    }

    /// What the last search did, as flat triples `[kind, from, to, ...]` with row-major cell
    /// indices; kind 0 = opened, 1 = closed, 2 = jump scan, 3 = jump point.
    #[wasm_bindgen(js_name = traceFlat)]
    pub fn trace_flat(&self) -> Vec<u32> {
        self.view.trace.clone()
    }

    /// What the planner knows about one cell: `{x, y, inMap, blocked, zone, k, h, onPath, g,
    /// clearanceCells}` (h is the octile distance to `(gx, gy)`, g the cost along the path).
    #[wasm_bindgen(js_name = cellInfo)]
    pub fn cell_info(&self, x: i32, y: i32, gx: i32, gy: i32) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        #[serde(rename_all = "camelCase")]
        struct Info {
            x: i32,
            y: i32,
            in_map: bool,
            blocked: bool,
            zone: Zone,
            k: f64,
            h: f64,
            on_path: bool,
            g: Option<f64>,
            clearance_cells: Option<f64>,
        }
        // Coordinates far off the map are clamped so the distance arithmetic cannot overflow.
        let lim = 1 << 24;
        let c = Cell::new(x.clamp(-lim, lim), y.clamp(-lim, lim));
        let goal = Cell::new(gx.clamp(-lim, lim), gy.clamp(-lim, lim));
        let map = self.planner.cost_map();
        let g = present::g_along(&self.path, map, c);
        let info = Info {
            x,
            y,
            in_map: map.in_bounds(c),
            blocked: self.planner.grid().is_blocked(c),
            zone: map.zone(c),
            k: map.k(c),
            h: search::octile(c, goal),
            on_path: g.is_some(),
            g,
            clearance_cells: Some(self.planner.distance().cell_distance(c)).filter(|d| d.is_finite()),
        };
        serde_wasm_bindgen::to_value(&info).map_err(js_err)
    }

    /// Takes a search path planned elsewhere (the page's worker, on its copy of this map) as the
    /// one [`Session::cell_info`] measures g along. An odd length or a cell off the map is an
    /// error and the path stays.
    #[wasm_bindgen(js_name = adoptSearchPath)]
    pub fn adopt_search_path(&mut self, flat_xy: &[i32]) -> Result<(), JsError> {
        let cells = cells_of(flat_xy, "the path")?;
        let grid = self.planner.grid();
        if let Some(c) = cells.iter().find(|&&c| !grid.in_bounds(c)) {
            return Err(JsError::new(&format!("path cell {c} is outside the {}×{} map", grid.width(), grid.height())));
        }
        self.path = cells;
        Ok(())
    }

    /// The queries of a MovingAI `.scen` file checked against this session's map
    /// ([`movingai::parse_scen_for`]: its size, and every start and goal on a free cell), as
    /// [`ScenQuery`] objects. The error names the line of the first bad query.
    #[wasm_bindgen(js_name = scenQueries)]
    pub fn scen_queries(&self, text: &str) -> Result<JsValue, JsError> {
        let queries = movingai::parse_scen_for(text, self.planner.grid(), &page_limits()).map_err(js_err)?;
        let out: Vec<ScenQuery> = queries.iter().map(ScenQuery::from).collect();
        serde_wasm_bindgen::to_value(&out).map_err(js_err)
    }

    /// Cost of the optimal path from start to goal with the current settings, for checks.
    #[wasm_bindgen(js_name = pathCost)]
    pub fn path_cost(&mut self, sx: i32, sy: i32, gx: i32, gy: i32) -> Result<f64, JsError> {
        self.planner.search_cost(Cell::new(sx, sy), Cell::new(gx, gy)).map_err(js_err)
    }
}
