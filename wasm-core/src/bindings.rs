//! The thin wasm-bindgen layer. No math here: each method forwards to a plain Rust module.
//! Buffers the hot path touches live on the Wasm heap and are exposed as pointers, which the
//! TypeScript wrapper (`web/core/`) turns into typed-array views, so a frame crosses the boundary
//! once with no copies.

use std::sync::Mutex;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console)]
    fn error(s: &str);
}

/// The last panic's message (a panic aborts the call with a trap; the TypeScript wrapper turns the
/// trap into an Error carrying this text).
static LAST_PANIC: Mutex<String> = Mutex::new(String::new());

/// Installs the panic hook: the message goes to the console and to `last_panic`.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        let msg = info.to_string();
        error(&format!("Blendface core panicked: {msg}"));
        if let Ok(mut last) = LAST_PANIC.lock() {
            *last = msg;
        }
    }));
}

/// The message of the last panic in the core ('' if none).
#[wasm_bindgen]
pub fn last_panic() -> String {
    LAST_PANIC.lock().map(|s| s.clone()).unwrap_or_default()
}

/// An error unless `len` is `want`.
fn expect_len(what: &str, len: usize, want: usize) -> Result<(), JsError> {
    if len == want {
        Ok(())
    } else {
        Err(JsError::new(&format!("{what}: expected {want} values, got {len}")))
    }
}

use crate::edit::brush::{Brush, Dab, Sculpt};
use crate::eval::{self, Rigid};
use glam::{Mat3, Vec3};
use crate::rig::Rig;
use crate::skin::Skin;
use crate::solve::drag::{DragOptions, DragSolver, Pin};
use crate::solve::Solver;

#[wasm_bindgen]
pub struct RigCore {
    rig: Rig,
    weights: Vec<f32>,
    coeffs: Vec<f32>,
    out: Vec<f32>,
    pose: Rigid,
    drag: Option<DragSolver>,
    pins: Vec<Pin>,
    anchor: Vec<f32>,
    info: [f64; 3],
    skin: Option<Skin>,
    /// Bumped whenever the bone matrices change (the drag caches skinned pin bases by it).
    skin_gen: u64,
    free: Vec<bool>,
    /// Surface points as drawn (x y z each): the pins' after `drag_pins`, or those of `points`.
    points: Vec<f32>,
    /// The morphed positions in the meshes' own bind-pose space (`evaluate_morph`), for drawing
    /// without GPU morph targets.
    morphed: Vec<f32>,
    /// Sculpting: the mesh's rings and mirror twins, the stroke in progress, and the morphed
    /// surface's bind-pose normals.
    sculpt: Option<Sculpt>,
    stroke: Option<(usize, Brush, Dab)>,
    normals: Vec<f32>,
}

#[wasm_bindgen]
impl RigCore {
    /// A rig from neutral positions (x y z per vertex).
    #[wasm_bindgen(constructor)]
    pub fn new(neutral: &[f32]) -> Result<RigCore, JsError> {
        let rig = Rig::new(neutral.to_vec()).map_err(|e| JsError::new(&e.to_string()))?;
        let nv = neutral.len();
        Ok(RigCore { rig, weights: Vec::new(), coeffs: Vec::new(), out: vec![0.0; nv], pose: Rigid::IDENTITY, drag: None, pins: Vec::new(), anchor: Vec::new(), info: [0.0; 3], skin: None, skin_gen: 0, free: Vec::new(), points: Vec::new(), morphed: vec![0.0; nv], sculpt: None, stroke: None, normals: vec![0.0; nv] })
    }

    /// Adds a target: `knots[j]` is shape j's weight; shape j has `counts[j]` vertices, whose
    /// indices and x y z deltas follow each other in `idx` and `xyz`.
    pub fn add_target(&mut self, name: &str, lo: f32, hi: f32, knots: &[f32], counts: &[u32], idx: &[u32], xyz: &[f32]) -> Result<usize, JsError> {
        if knots.len() != counts.len() {
            return Err(JsError::new("knots and counts differ in length"));
        }
        let mut shapes = Vec::with_capacity(knots.len());
        let (mut o, mut total) = (0usize, 0usize);
        for (j, &c) in counts.iter().enumerate() {
            let c = c as usize;
            total += c;
            if total > idx.len() || total * 3 > xyz.len() {
                return Err(JsError::new("counts exceed the index or delta data"));
            }
            shapes.push((knots[j], idx[o..o + c].to_vec(), xyz[o * 3..(o + c) * 3].to_vec()));
            o += c;
        }
        let k = self.rig.add_target(name, lo, hi, shapes).map_err(|e| JsError::new(&e.to_string()))?;
        self.weights.push(0.0);
        self.free.push(true);
        self.coeffs.resize(self.rig.shape_count(), 0.0);
        self.drag = None;
        Ok(k)
    }

    /// Skins the rig: 4 joint indices and 4 weights per vertex into a table of `bone_count` bone
    /// matrices (write them through `bones_ptr`, then call `bones_changed`).
    pub fn set_skin(&mut self, joints: &[u32], weights: &[f32], bone_count: usize) -> Result<(), JsError> {
        let skin = Skin::new(self.rig.vertex_count(), joints.to_vec(), weights.to_vec(), bone_count).map_err(|e| JsError::new(&e.to_string()))?;
        self.skin = Some(skin);
        self.skin_gen += 1;
        Ok(())
    }
    /// Pointer to the bone matrices (12 floats per bone: a row-major 3×4 map into root space).
    pub fn bones_ptr(&mut self) -> *mut f32 {
        self.skin.as_mut().map_or(std::ptr::null_mut(), |s| s.bones.as_mut_ptr())
    }
    pub fn bone_count(&self) -> usize {
        self.skin.as_ref().map_or(0, |s| s.bone_count())
    }
    /// Call after writing the bone matrices; refuses non-finite ones.
    pub fn bones_changed(&mut self) -> Result<(), JsError> {
        self.skin_gen += 1;
        match &self.skin {
            Some(s) => s.check_bones().map_err(|e| JsError::new(&e.to_string())),
            None => Ok(()),
        }
    }
    /// Which targets drags may move: one byte per target (0: keep its weight).
    pub fn set_drag_free(&mut self, free: &[u8]) -> Result<(), JsError> {
        if free.len() != self.free.len() {
            return Err(JsError::new("set_drag_free: one flag per target"));
        }
        for (f, &v) in self.free.iter_mut().zip(free) {
            *f = v != 0;
        }
        if let Some(d) = self.drag.as_mut() {
            d.set_free(&self.free);
        }
        Ok(())
    }

    pub fn vertex_count(&self) -> usize {
        self.rig.vertex_count()
    }
    pub fn target_count(&self) -> usize {
        self.rig.targets.len()
    }
    pub fn shape_count(&self) -> usize {
        self.rig.shape_count()
    }
    /// Pointer to the weights (one f32 per target), read by `evaluate` and written by `drag`.
    pub fn weights_ptr(&self) -> *const f32 {
        self.weights.as_ptr()
    }
    /// Pointer to the shape coefficients (one f32 per shape: three.js morphTargetInfluences).
    pub fn coeffs_ptr(&self) -> *const f32 {
        self.coeffs.as_ptr()
    }
    /// Pointer to the evaluated positions (x y z per vertex).
    pub fn out_ptr(&self) -> *const f32 {
        self.out.as_ptr()
    }
    /// Pointer to the last solve's [objective, iterations, status].
    pub fn info_ptr(&self) -> *const f64 {
        self.info.as_ptr()
    }

    /// Head pose: row-major 3×3 `r` and translation `t`.
    pub fn set_pose(&mut self, r: &[f32], t: &[f32]) -> Result<(), JsError> {
        expect_len("set_pose: rotation", r.len(), 9)?;
        expect_len("set_pose: translation", t.len(), 3)?;
        if r.iter().chain(t).any(|v| !v.is_finite()) {
            return Err(JsError::new("set_pose: the pose is not finite"));
        }
        self.pose.r.copy_from_slice(r);
        self.pose.t.copy_from_slice(t);
        Ok(())
    }

    /// Weights → shape coefficients (in the coefficient buffer).
    pub fn update_coefficients(&mut self) {
        self.rig.coefficients(&self.weights, &mut self.coeffs);
    }

    /// Evaluates Eq 2.4 at the current weights and pose into the output buffer.
    pub fn evaluate(&mut self) {
        self.rig.coefficients(&self.weights, &mut self.coeffs);
        eval::evaluate_skinned(&self.rig, &self.coeffs, self.skin.as_ref(), &self.pose, &mut self.out);
    }

    /// Evaluates the morph alone (Eq 2.3 at the current weights, no skin, no pose) into the morphed
    /// buffer (`morphed_ptr`): what a mesh drawn without GPU morph targets shows in its own space.
    pub fn evaluate_morph(&mut self) {
        self.rig.coefficients(&self.weights, &mut self.coeffs);
        eval::evaluate_coefficients(&self.rig, &self.coeffs, &Rigid::IDENTITY, &mut self.morphed);
    }
    /// Pointer to the morphed buffer (x y z per vertex; fixed for the rig's life).
    pub fn morphed_ptr(&self) -> *const f32 {
        self.morphed.as_ptr()
    }

    /// Starts a drag: remembers the current weights as the anchor w0.
    pub fn begin_drag(&mut self) {
        self.anchor.clear();
        self.anchor.extend_from_slice(&self.weights);
        if self.drag.is_none() {
            let mut d = DragSolver::new(&self.rig);
            d.set_free(&self.free);
            self.drag = Some(d);
        }
        // distances in units of the mesh as drawn (skinning or a node's scale can change its size)
        if self.skin.is_some() {
            self.evaluate();
            if let Some(d) = self.drag.as_mut() {
                d.set_scale_from(&self.out);
            }
        }
    }

    /// One drag step in one call: sets the pins (per pin, 3 vertex indices in `vertices` and 13
    /// floats in `data`: barycentric (3), target in rig space (3), plane flag (1: only the miss
    /// along u, v counts; 0: hold in 3D), u (3), v (3)), solves, updates the shape coefficients,
    /// and writes each pin's position as drawn at the new weights into the points buffer
    /// (`points_ptr`, 3 per pin). Returns the solver status bits.
    pub fn drag_pins(&mut self, vertices: &[u32], data: &[f32], anchor: f64, l2: f64) -> Result<u32, JsError> {
        self.set_pins(vertices, data)?;
        let status = self.solve_drag(anchor, l2);
        self.update_coefficients();
        self.points.clear();
        for k in 0..self.pins.len() {
            let (v, b) = (self.pins[k].vertices, self.pins[k].bary);
            self.push_point(v, b);
        }
        Ok(status)
    }

    /// Surface points as drawn at the current coefficients (call `update_coefficients` after
    /// writing weights): per point 3 vertex indices in `vertices` and 3 barycentric weights in
    /// `bary`; the positions go to the points buffer (`points_ptr`, 3 per point).
    pub fn points(&mut self, vertices: &[u32], bary: &[f32]) -> Result<(), JsError> {
        if vertices.len() % 3 != 0 || bary.len() != vertices.len() {
            return Err(JsError::new("points: 3 vertex indices and 3 barycentric weights per point"));
        }
        let nv = self.rig.vertex_count() as u32;
        if vertices.iter().any(|&v| v >= nv) {
            return Err(JsError::new("points: vertex index out of range"));
        }
        self.points.clear();
        for (v, b) in vertices.chunks_exact(3).zip(bary.chunks_exact(3)) {
            self.push_point([v[0], v[1], v[2]], [b[0], b[1], b[2]]);
        }
        Ok(())
    }

    /// Pointer to the points buffer (valid until the next `drag_pins` or `points`).
    pub fn points_ptr(&self) -> *const f32 {
        self.points.as_ptr()
    }

    /// Retargets a marker take onto the rig (see `retarget::marker_solve`): per marker its 3
    /// vertices and barycentric weights on the surface, per frame every marker's target in rig
    /// space (`frames` × markers × 3) and validity byte. Frames are solved in order, each warm
    /// started from and pulled towards the one before (from the current weights for the first).
    /// Returns the weights, `frames` × targets. The current weights end at the last frame's.
    #[allow(clippy::too_many_arguments)]
    pub fn retarget_markers(&mut self, vertices: &[u32], bary: &[f32], targets: &[f32], valid: &[u8], frames: usize, temporal: f64, l2: f64, l1: f64) -> Result<Vec<f32>, JsError> {
        let m = vertices.len() / 3;
        if vertices.len() != m * 3 || bary.len() != m * 3 || targets.len() != frames * m * 3 || valid.len() != frames * m {
            return Err(JsError::new("retarget_markers: array sizes do not match"));
        }
        let nv = self.rig.vertex_count() as u32;
        if vertices.iter().any(|&v| v >= nv) || targets.iter().any(|v| !v.is_finite()) {
            return Err(JsError::new("retarget_markers: a vertex index is out of range or a target is not finite"));
        }
        let verts: Vec<[u32; 3]> = vertices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let bar: Vec<[f32; 3]> = bary.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let mut solver = crate::retarget::marker_solve::MarkerSolver::new(&self.rig);
        solver.set_free(&self.free);
        solver.reset(&self.weights);
        let n = self.rig.targets.len();
        let mut out = vec![0.0f32; frames * n];
        let opt = crate::retarget::marker_solve::MarkerOptions { temporal, l2, l1 };
        let skin = self.skin.as_ref().map(|s| (s, self.skin_gen));
        let mut w = self.weights.clone();
        for f in 0..frames {
            solver.solve_frame(&self.rig, skin, &verts, &bar, &targets[f * m * 3..(f + 1) * m * 3], &valid[f * m..(f + 1) * m], &mut w, &opt);
            out[f * n..(f + 1) * n].copy_from_slice(&w);
        }
        self.weights.copy_from_slice(&w);
        self.update_coefficients();
        Ok(out)
    }

    /// Makes target `k` a combination target: its weight becomes the product of the `drivers`'
    /// weights (two or more other primary targets; empty makes it primary again).
    pub fn set_drivers(&mut self, k: usize, drivers: &[u32]) -> Result<(), JsError> {
        let d: Vec<usize> = drivers.iter().map(|&i| i as usize).collect();
        self.rig.set_drivers(k, &d).map_err(|e| JsError::new(&e.to_string()))?;
        self.drag = None;
        Ok(())
    }

    /// Shape `s`'s delta, dense (x y z per vertex; a copy).
    pub fn shape_delta(&self, s: usize) -> Result<Vec<f32>, JsError> {
        self.dense_shape(s).ok_or_else(|| JsError::new("shape_delta: no such shape"))
    }

    /// Sets the mesh up for sculpting: its triangles (3 vertex indices each) and mirror twins (one
    /// per vertex, -1 for none; empty for no symmetry). Clears the mask.
    pub fn sculpt_setup(&mut self, triangles: &[u32], twin: &[i32]) -> Result<(), JsError> {
        if triangles.len() % 3 != 0 || (!twin.is_empty() && twin.len() != self.rig.vertex_count()) {
            return Err(JsError::new("sculpt_setup: 3 indices per triangle and one twin per vertex"));
        }
        self.sculpt = Some(Sculpt::new(self.rig.vertex_count(), triangles, twin));
        self.stroke = None;
        Ok(())
    }

    /// Pointer to the sculpt mask (one f32 per vertex, 1 = protected); null before `sculpt_setup`.
    pub fn mask_ptr(&mut self) -> *mut f32 {
        self.sculpt.as_mut().map_or(std::ptr::null_mut(), |s| s.mask.as_mut_ptr())
    }

    /// Pointer to the bind-pose normals of the morphed surface (kept up to date by strokes).
    pub fn normals_ptr(&self) -> *const f32 {
        self.normals.as_ptr()
    }

    /// Starts a stroke on shape `shape` with brush `brush` (0 grab, 1 smooth, 2 inflate, 3 relax,
    /// 4 mask) centred at `center` (root space, as drawn) with `radius`, on vertices
    /// `first..end`, `strength`, mirrored when `symmetric`. What the stroke draws is divided by the
    /// shape's coefficient in the current mix (edit in context); refused when it is ~0. The morphed
    /// buffer and the normals then follow the stroke. Returns the vertices a grab holds (0 for the
    /// painting brushes).
    #[allow(clippy::too_many_arguments)]
    pub fn stroke_begin(&mut self, shape: usize, brush: u32, center: &[f32], radius: f32, first: usize, end: usize, strength: f32, symmetric: bool) -> Result<usize, JsError> {
        expect_len("stroke_begin: center", center.len(), 3)?;
        let brush = Brush::from_code(brush).ok_or_else(|| JsError::new("stroke_begin: unknown brush"))?;
        if shape >= self.rig.shape_count() {
            return Err(JsError::new("stroke_begin: no such shape"));
        }
        if !(radius > 0.0 && radius.is_finite()) || center.iter().any(|v| !v.is_finite()) {
            return Err(JsError::new("stroke_begin: the brush centre and radius must be finite, the radius positive"));
        }
        self.evaluate();
        self.evaluate_morph();
        let c = self.coeffs[shape];
        if c.abs() < 1e-3 && brush != Brush::Mask {
            return Err(JsError::new("stroke_begin: the edited target is at weight ~0 in the current mix"));
        }
        let sculpt = self.sculpt.as_mut().ok_or_else(|| JsError::new("stroke_begin: call sculpt_setup first"))?;
        let delta = self.rig.dense_shape_mut(shape).ok_or_else(|| JsError::new("stroke_begin: no such shape"))?;
        sculpt.begin(delta, &self.morphed, c);
        sculpt.normals(&self.morphed, &[], &mut self.normals);
        let dab = Dab { center: Vec3::from_slice(center), radius, first, end, strength, symmetric, scale: 1.0 / c };
        self.drag = None;
        let held = if brush == Brush::Grab {
            let (skin, pose) = (self.skin.as_ref(), self.pose);
            let r = Mat3::from_cols(Vec3::new(pose.r[0], pose.r[3], pose.r[6]), Vec3::new(pose.r[1], pose.r[4], pose.r[7]), Vec3::new(pose.r[2], pose.r[5], pose.r[8]));
            let linear = |v: usize| match skin {
                Some(s) => {
                    let m = s.matrix(v);
                    r * Mat3::from_cols(Vec3::new(m[0], m[4], m[8]), Vec3::new(m[1], m[5], m[9]), Vec3::new(m[2], m[6], m[10]))
                }
                None => r,
            };
            sculpt.begin_grab(delta, &self.out, &dab, linear)
        } else {
            0
        };
        self.stroke = Some((shape, brush, dab));
        Ok(held)
    }

    /// One grab step: the held vertices move by their weights × the move (x, y, z in root space,
    /// from where the stroke began). Scalars in, nothing allocated.
    pub fn stroke_grab(&mut self, x: f32, y: f32, z: f32) -> Result<(), JsError> {
        let (shape, brush, dab) = self.stroke.ok_or_else(|| JsError::new("stroke_grab: no stroke in progress"))?;
        if brush != Brush::Grab || !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(JsError::new("stroke_grab: the stroke is not a grab, or the move is not finite"));
        }
        let sculpt = self.sculpt.as_mut().unwrap();
        let delta = self.rig.dense_shape_mut(shape).unwrap();
        sculpt.grab(delta, &mut self.morphed, &mut self.normals, Vec3::new(x, y, z), dab.scale);
        Ok(())
    }

    /// One dab of the painting brush in progress at the centre (x, y, z in root space, as drawn).
    /// Returns how many vertices it touched.
    pub fn stroke_dab(&mut self, x: f32, y: f32, z: f32) -> Result<usize, JsError> {
        let (shape, brush, mut dab) = self.stroke.ok_or_else(|| JsError::new("stroke_dab: no stroke in progress"))?;
        if brush == Brush::Grab || !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(JsError::new("stroke_dab: the stroke is a grab, or the centre is not finite"));
        }
        dab.center = Vec3::new(x, y, z);
        let sculpt = self.sculpt.as_mut().unwrap();
        let delta = self.rig.dense_shape_mut(shape).unwrap();
        let n = sculpt.dab(brush, delta, &mut self.morphed, &mut self.normals, &self.out, &dab);
        // the drawn positions of what moved, for the next dab's distances
        for &v in sculpt.dirty() {
            let v = v as usize;
            let p = [self.morphed[v * 3], self.morphed[v * 3 + 1], self.morphed[v * 3 + 2]];
            let q = self.pose.apply(self.skin.as_ref().map_or(p, |s| s.apply(v, p)));
            self.out[v * 3..v * 3 + 3].copy_from_slice(&q);
        }
        Ok(n)
    }

    /// Ends the stroke in progress (the shape keeps its edited delta).
    pub fn stroke_end(&mut self) {
        self.stroke = None;
        self.rig.coefficients(&self.weights, &mut self.coeffs);
    }

    /// Whether a stroke is in progress.
    pub fn stroking(&self) -> bool {
        self.stroke.is_some()
    }

    /// The Laplacian energy of shape `s` over vertices `first..end` (see `edit::brush`).
    pub fn laplacian_energy(&mut self, s: usize, first: usize, end: usize) -> Result<f64, JsError> {
        let sculpt = self.sculpt.as_ref().ok_or_else(|| JsError::new("laplacian_energy: call sculpt_setup first"))?;
        let d = self.dense_shape(s).ok_or_else(|| JsError::new("laplacian_energy: no such shape"))?;
        Ok(sculpt.laplacian_energy(&d, first, end))
    }
}

/// The drag step's parts (not exported: `drag_pins` is the one call).
impl RigCore {
    /// Shape `s` (flattened order) as a dense delta (a copy), or None.
    fn dense_shape(&self, s: usize) -> Option<Vec<f32>> {
        let shape = self.rig.targets.iter().flat_map(|t| t.shapes.iter()).nth(s)?;
        let mut d = vec![0.0f32; self.rig.neutral.len()];
        eval::add_delta(&mut d, &shape.delta, 1.0);
        Some(d)
    }

    fn set_pins(&mut self, vertices: &[u32], data: &[f32]) -> Result<(), JsError> {
        let n = vertices.len() / 3;
        if data.len() != n * 13 || vertices.len() != n * 3 {
            return Err(JsError::new("drag_pins: 3 vertex indices and 13 floats per pin"));
        }
        let nv = self.rig.vertex_count() as u32;
        if vertices.iter().any(|&v| v >= nv) {
            return Err(JsError::new("drag_pins: vertex index out of range"));
        }
        self.pins.clear();
        for k in 0..n {
            let d = &data[k * 13..(k + 1) * 13];
            self.pins.push(Pin {
                vertices: [vertices[k * 3], vertices[k * 3 + 1], vertices[k * 3 + 2]],
                bary: [d[0], d[1], d[2]],
                target: [d[3], d[4], d[5]],
                plane: if d[6] != 0.0 { Some(([d[7], d[8], d[9]], [d[10], d[11], d[12]])) } else { None },
            });
        }
        Ok(())
    }

    /// Solves the drag problem for the current pins, updating the weights in place.
    fn solve_drag(&mut self, anchor: f64, l2: f64) -> u32 {
        if self.drag.is_none() {
            self.begin_drag();
        }
        let d = self.drag.as_mut().unwrap();
        let opt = DragOptions { anchor, l2, ..Default::default() };
        let skin = self.skin.as_ref().map(|s| (s, self.skin_gen));
        let info = d.solve_skinned(&self.rig, skin, &self.pins, &self.anchor, &mut self.weights, &opt);
        self.info = [info.objective, info.iterations as f64, info.status as f64];
        info.status
    }

    /// Appends one surface point as drawn (morph at the current coefficients, skin, pose) to the points buffer.
    fn push_point(&mut self, vertices: [u32; 3], bary: [f32; 3]) {
        let q = eval::evaluate_point(&self.rig, &self.coeffs, self.skin.as_ref(), &self.pose, vertices, bary);
        self.points.extend_from_slice(&q);
    }
}

/// The shared solver, for problems built in TypeScript (benchmarks, tracking).
#[wasm_bindgen]
pub struct SolverCore {
    solver: Solver,
    w: Vec<f32>,
    info: [f64; 3],
}

#[wasm_bindgen]
impl SolverCore {
    #[wasm_bindgen(constructor)]
    pub fn new(n: usize) -> SolverCore {
        SolverCore { solver: Solver::new(n), w: vec![0.0; n], info: [0.0; 3] }
    }
    pub fn set_matrix(&mut self, rows: usize, a: &[f64]) -> Result<(), JsError> {
        expect_len("set_matrix: A (rows × n)", a.len(), rows * self.w.len())?;
        self.solver.set_matrix(rows, a);
        Ok(())
    }
    pub fn set_rhs(&mut self, b: &[f64]) -> Result<(), JsError> {
        expect_len("set_rhs: b (one per row of A)", b.len(), self.solver.rows())?;
        self.solver.set_rhs(b);
        Ok(())
    }
    pub fn set_bounds(&mut self, lo: &[f64], hi: &[f64]) -> Result<(), JsError> {
        expect_len("set_bounds: lo", lo.len(), self.w.len())?;
        expect_len("set_bounds: hi", hi.len(), self.w.len())?;
        self.solver.lo.copy_from_slice(lo);
        self.solver.hi.copy_from_slice(hi);
        Ok(())
    }
    pub fn set_regularization(&mut self, l2: &[f64], l1: &[f64]) -> Result<(), JsError> {
        expect_len("set_regularization: l2", l2.len(), self.w.len())?;
        expect_len("set_regularization: l1", l1.len(), self.w.len())?;
        self.solver.l2.copy_from_slice(l2);
        self.solver.l1.copy_from_slice(l1);
        Ok(())
    }
    /// Temporal term λt‖w − w_prev‖²; w_prev is the previous solution (see `solve`).
    pub fn set_temporal(&mut self, lambda: f64) {
        self.solver.temporal = lambda;
    }
    pub fn set_anchor(&mut self, alpha: f64, w0: &[f64]) -> Result<(), JsError> {
        expect_len("set_anchor: w0", w0.len(), self.w.len())?;
        self.solver.anchor = alpha;
        self.solver.w0.copy_from_slice(w0);
        Ok(())
    }
    pub fn w_ptr(&self) -> *const f32 {
        self.w.as_ptr()
    }
    pub fn info_ptr(&self) -> *const f64 {
        self.info.as_ptr()
    }
    /// Solves warm-started from the weight buffer; the previous solution becomes w_prev.
    pub fn solve(&mut self) -> u32 {
        for (p, &w) in self.solver.w_prev.iter_mut().zip(self.w.iter()) {
            *p = w as f64;
        }
        let info = self.solver.solve_f32(&mut self.w);
        self.info = [info.objective, info.iterations as f64, info.status as f64];
        info.status
    }
}

/// Landmark fitting for webcam tracking (see `solve::landmarks`).
#[wasm_bindgen]
pub struct FaceFitCore {
    fit: crate::solve::landmarks::LandmarkFitter,
    /// [weights (n) | s, r (9), t (3) | objective, iterations, status]
    out: Vec<f32>,
}

#[wasm_bindgen]
impl FaceFitCore {
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)]
    pub fn new(neutral: &[f32], basis: &[f32], n_targets: usize, landmark_w: &[f32], pose_ids: &[u32], pose_w: &[f32], lo: &[f32], hi: &[f32], l2: f64, l1: f64, temporal: f64, pose_depth: f64) -> Result<FaceFitCore, JsError> {
        let n_lm = neutral.len() / 3;
        if basis.len() != n_targets * n_lm * 3 || (landmark_w.len() != n_lm && landmark_w.len() != n_lm * 3) || pose_ids.len() != pose_w.len() || lo.len() != n_targets || hi.len() != n_targets {
            return Err(JsError::new("FaceFitCore: array sizes do not match"));
        }
        if pose_ids.iter().any(|&i| i as usize >= n_lm) {
            return Err(JsError::new("FaceFitCore: pose landmark index out of range"));
        }
        let opt = crate::solve::landmarks::FitOptions { l2, l1, temporal, pose_depth, ..Default::default() };
        let fit = crate::solve::landmarks::LandmarkFitter::new(neutral, basis, n_targets, landmark_w, pose_ids, pose_w, lo, hi, opt);
        Ok(FaceFitCore { fit, out: vec![0.0; n_targets + 13 + 3] })
    }
    /// Fits one frame (3 floats per landmark); results in the output buffer. Returns the status.
    pub fn fit(&mut self, obs: &[f32]) -> u32 {
        let info = self.fit.fit(obs);
        let n = self.fit.w.len();
        for k in 0..n {
            self.out[k] = self.fit.w[k] as f32;
        }
        let p = self.fit.pose;
        self.out[n] = p.s as f32;
        for k in 0..9 {
            self.out[n + 1 + k] = p.r[k] as f32;
        }
        for k in 0..3 {
            self.out[n + 10 + k] = p.t[k] as f32;
        }
        self.out[n + 13] = info.objective as f32;
        self.out[n + 14] = info.iterations as f32;
        self.out[n + 15] = info.status as f32;
        info.status
    }
    pub fn out_ptr(&self) -> *const f32 {
        self.out.as_ptr()
    }
    pub fn out_len(&self) -> usize {
        self.out.len()
    }
    /// The last frame's landmarks in the rig's frame less the neutral (diagnostics; a copy).
    pub fn delta(&self) -> Vec<f32> {
        self.fit.delta.clone()
    }
    pub fn reset_pose(&mut self) {
        self.fit.reset_pose();
    }
    /// Per-target sparsity penalties, one per target, replacing the uniform `l1` (negative or
    /// non-finite entries leave that target's as it was).
    pub fn set_l1(&mut self, l1: &[f32]) {
        self.fit.set_l1(l1);
    }
    /// Per-target L2 weights, one per target, replacing the uniform `l2` (as `set_l1`).
    pub fn set_l2(&mut self, l2: &[f32]) {
        self.fit.set_l2(l2);
    }
    /// Evidence for the next fits: per target a value and its strength relative to the landmarks'.
    pub fn set_evidence(&mut self, values: &[f32], strengths: &[f32]) {
        self.fit.set_evidence(values, strengths);
    }
    /// Target `k`'s landmark shape replaced by a personal one (3 per landmark, rig frame).
    pub fn set_target_shape(&mut self, k: usize, shape: &[f32]) {
        self.fit.set_target_shape(k, Some(shape));
    }
    /// Target `k` back to the rig's own shape.
    pub fn reset_target_shape(&mut self, k: usize) {
        self.fit.set_target_shape(k, None);
    }
    pub fn calibrate(&mut self, obs: &[f32]) {
        self.fit.calibrate(obs);
    }
    pub fn finish_calibration(&mut self) -> usize {
        self.fit.finish_calibration()
    }
    pub fn reset_calibration(&mut self) {
        self.fit.reset_calibration();
    }
}

/// The similarity (scale, rotation, translation) minimising Σ wᵢ ‖s R aᵢ + t − bᵢ‖² (see
/// `pose::weighted_similarity`): x y z per point in `a` and `b`, one weight per point. Returns
/// [s, R row-major (9), t (3)].
#[wasm_bindgen]
pub fn similarity_fit(a: &[f32], b: &[f32], w: &[f32]) -> Result<Vec<f64>, JsError> {
    if a.len() != b.len() || a.len() != w.len() * 3 {
        return Err(JsError::new("similarity_fit: 3 values per point in both sets, one weight per point"));
    }
    let pa: Vec<[f64; 3]> = a.chunks_exact(3).map(|p| [p[0] as f64, p[1] as f64, p[2] as f64]).collect();
    let pb: Vec<[f64; 3]> = b.chunks_exact(3).map(|p| [p[0] as f64, p[1] as f64, p[2] as f64]).collect();
    let ww: Vec<f64> = w.iter().map(|&x| x as f64).collect();
    let m = crate::pose::weighted_similarity(&pa, &pb, &ww);
    let mut out = Vec::with_capacity(13);
    out.push(m.s);
    out.extend_from_slice(&m.r);
    out.extend_from_slice(&m.t);
    Ok(out)
}

/// A marker take with the head's motion taken out (see `retarget::stabilise`).
#[wasm_bindgen]
pub struct StabilisedMarkers {
    xyz: Vec<f32>,
    poses: Vec<f32>,
    spread: Vec<f64>,
    weights: Vec<f64>,
}

#[wasm_bindgen]
impl StabilisedMarkers {
    /// Stabilises `frames` × `markers` positions (x y z, frame-major) with their validity bytes:
    /// the `keep` markers that spread least (or the ones flagged in `pick`, when it is not empty)
    /// carry the head fit, every frame mapped back into frame `reference`'s head pose.
    #[wasm_bindgen(constructor)]
    pub fn new(xyz: &[f32], valid: &[u8], markers: usize, frames: usize, reference: usize, keep: usize, pick: &[u8]) -> Result<StabilisedMarkers, JsError> {
        if markers == 0 || frames == 0 || xyz.len() != markers * frames * 3 || valid.len() != markers * frames || reference >= frames || (!pick.is_empty() && pick.len() != markers) {
            return Err(JsError::new("StabilisedMarkers: array sizes do not match"));
        }
        use crate::retarget::stabilise::*;
        let spread = marker_spread(xyz, valid, markers, frames, reference);
        let weights = if pick.iter().filter(|&&p| p != 0).count() >= 3 { pick.iter().map(|&p| if p != 0 { 1.0 } else { 0.0 }).collect() } else { stable_weights(&spread, keep) };
        let poses = rigid_poses(xyz, valid, markers, frames, reference, &weights);
        let out = stabilised(xyz, valid, markers, &poses);
        let mut p = Vec::with_capacity(frames * 12);
        for q in &poses {
            p.extend(q.r.iter().map(|&v| v as f32));
            p.extend(q.t.iter().map(|&v| v as f32));
        }
        Ok(StabilisedMarkers { xyz: out, poses: p, spread, weights })
    }
    /// The stabilised positions (frame-major, x y z).
    pub fn xyz(&self) -> Vec<f32> {
        self.xyz.clone()
    }
    /// Per frame the head's rigid map from the reference frame: row-major R (9) then t (3).
    pub fn poses(&self) -> Vec<f32> {
        self.poses.clone()
    }
    /// Per marker, its RMS spread after the rough alignment (small: rides on the skull).
    pub fn spread(&self) -> Vec<f64> {
        self.spread.clone()
    }
    /// Per marker, its weight in the head fit (1: used).
    pub fn weights(&self) -> Vec<f64> {
        self.weights.clone()
    }
}

/// Splits `delta` into left and right halves across x = 0 of `neutral` over `width` (see
/// `edit::split`): the left half then the right half, one after the other.
#[wasm_bindgen]
pub fn split_left_right(neutral: &[f32], delta: &[f32], width: f32) -> Result<Vec<f32>, JsError> {
    if neutral.len() != delta.len() || neutral.len() % 3 != 0 {
        return Err(JsError::new("split_left_right: the delta and the neutral differ in length"));
    }
    let (mut l, r) = crate::edit::split::split_left_right(neutral, delta, width);
    l.extend_from_slice(&r);
    Ok(l)
}

/// `delta` flipped to the other side through the mirror `twin`s (see `edit::split::mirrored`).
#[wasm_bindgen]
pub fn mirrored(delta: &[f32], twin: &[i32]) -> Result<Vec<f32>, JsError> {
    if delta.len() != twin.len() * 3 {
        return Err(JsError::new("mirrored: one twin per vertex"));
    }
    Ok(crate::edit::split::mirrored(delta, twin))
}

/// Principal components of targets (see `edit::pca`).
#[wasm_bindgen]
pub struct PcaCore {
    pca: crate::edit::pca::Pca,
}

#[wasm_bindgen]
impl PcaCore {
    /// PCA of `n` dense deltas laid end to end in `deltas`, keeping `k` components.
    #[wasm_bindgen(constructor)]
    pub fn new(deltas: &[f32], n: usize, k: usize) -> Result<PcaCore, JsError> {
        if n == 0 || deltas.len() % n != 0 || (deltas.len() / n) % 3 != 0 {
            return Err(JsError::new("PcaCore: the deltas must be n equal dense deltas"));
        }
        let len = deltas.len() / n;
        let parts: Vec<&[f32]> = deltas.chunks_exact(len).collect();
        Ok(PcaCore { pca: crate::edit::pca::pca(&parts, k) })
    }
    /// How many components were kept.
    pub fn kept(&self) -> usize {
        self.pca.components.len()
    }
    /// Every eigenvalue, descending.
    pub fn variance(&self) -> Vec<f64> {
        self.pca.variance.clone()
    }
    /// Per target, its coordinates on the kept components (target-major).
    pub fn coords(&self) -> Vec<f32> {
        self.pca.coords.clone()
    }
    /// Per target, the largest vertex error of its rebuild from the kept components.
    pub fn error(&self) -> Vec<f32> {
        self.pca.error.clone()
    }
    /// Component `j` (unit norm, x y z per vertex).
    pub fn component(&self, j: usize) -> Vec<f32> {
        self.pca.components.get(j).cloned().unwrap_or_default()
    }
}

/// The X-symmetry map of `positions` (x y z per vertex; see `edit::mirror`): per vertex its
/// twin's index, or -1 when none is within `tolerance`.
#[wasm_bindgen]
pub fn mirror_map(positions: &[f32], tolerance: f32) -> Result<Vec<i32>, JsError> {
    if positions.len() % 3 != 0 {
        return Err(JsError::new("mirror_map: 3 values per vertex"));
    }
    Ok(crate::edit::mirror::mirror_map(positions, tolerance).twin)
}

use crate::rigging::{closest::ClosestPoints, mesh::TriMesh, nicp::*, onto_mesh::Binding, transfer::Transfer};
use glam::DVec3;

fn dvecs(p: &[f32]) -> Vec<DVec3> {
    p.chunks_exact(3).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect()
}

fn flat(p: &[DVec3]) -> Vec<f32> {
    p.iter().flat_map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect()
}

/// A non-rigid ICP registration of the template onto a head (see `rigging::nicp`), run a round at
/// a time so the caller can show progress and cancel between rounds.
#[wasm_bindgen]
pub struct RegistrationCore {
    nicp: Nicp,
    target: ClosestPoints,
    normals: Vec<DVec3>,
}

#[wasm_bindgen]
impl RegistrationCore {
    /// The template (placed near the head) and the head, as x y z and triangle indices, both in
    /// the template's frame; landmarks as template vertex, point (x y z) and weight; the options
    /// of `NicpOptions` (an empty `stiffness` keeps its default schedule).
    #[wasm_bindgen(constructor)]
    pub fn new(template: &[f32], template_tri: &[u32], head: &[f32], head_tri: &[u32], lm_vertex: &[u32], lm_point: &[f32], lm_weight: &[f32], stiffness: &[f64], rounds: usize, landmark_weight: f64, reject: f64, normal_cos: f64, plane: f64) -> Result<RegistrationCore, JsError> {
        if lm_point.len() != lm_vertex.len() * 3 || lm_weight.len() != lm_vertex.len() {
            return Err(JsError::new("RegistrationCore: one point (3 values) and one weight per landmark"));
        }
        let t = TriMesh::from_flat(template, template_tri).map_err(|e| JsError::new(&format!("template: {e}")))?;
        let h = TriMesh::from_flat(head, head_tri).map_err(|e| JsError::new(&format!("head: {e}")))?;
        if h.tri.is_empty() {
            return Err(JsError::new("the head has no triangles"));
        }
        let lms = lm_vertex
            .iter()
            .enumerate()
            .map(|(i, &v)| Landmark { vertex: v, point: DVec3::new(lm_point[i * 3] as f64, lm_point[i * 3 + 1] as f64, lm_point[i * 3 + 2] as f64), weight: lm_weight[i] as f64 })
            .collect();
        let mut o = NicpOptions { rounds: rounds.max(1), landmark_weight, reject, normal_cos, plane, ..Default::default() };
        if !stiffness.is_empty() {
            o.stiffness = stiffness.to_vec();
        }
        let normals = h.normals_at(&h.pos);
        Ok(RegistrationCore { target: ClosestPoints::new(&h), normals, nicp: Nicp::new(t, lms, o) })
    }
    /// Runs one round; returns the fraction done.
    pub fn step(&mut self) -> Result<f64, JsError> {
        self.nicp.step(&self.target, &self.normals).map_err(|e| JsError::new(&e))?;
        Ok(self.nicp.progress())
    }
    pub fn done(&self) -> bool {
        self.nicp.done()
    }
    /// The template's current positions (x y z).
    pub fn positions(&self) -> Vec<f32> {
        flat(self.nicp.positions())
    }
    /// [fit RMS, accepted correspondences, landmark RMS] of the last round.
    pub fn report(&self) -> Vec<f64> {
        let r = self.nicp.report();
        vec![r.fit_rms, r.accepted as f64, r.landmark_rms]
    }
    /// Distance from each of `points` (x y z) to the head surface (∞ beyond `reach`).
    pub fn distances(&self, points: &[f32], reach: f64) -> Vec<f64> {
        dvecs(points).into_iter().map(|p| self.target.nearest(p, reach).map_or(f64::INFINITY, |h| h.dist)).collect()
    }
}

/// Deformation transfer from the template to its registered copy, and the binding that carries
/// the registered copy's displacements onto the head's own vertices (see `rigging::transfer`,
/// `rigging::onto_mesh`). Everything in the template's frame.
#[wasm_bindgen]
pub struct TransferCore {
    transfer: Transfer,
    source: Vec<DVec3>,
    binding: Binding,
    hold_below: f64,
}

#[wasm_bindgen]
impl TransferCore {
    /// The template's rest positions and triangles, its registered positions, and the head's
    /// vertices; head vertices within `near` of the registered template move fully, fading to
    /// none at `far`. Source vertices moving less than `hold_below` are held in place.
    #[wasm_bindgen(constructor)]
    pub fn new(template: &[f32], template_tri: &[u32], registered: &[f32], head: &[f32], near: f64, far: f64, hold_below: f64) -> Result<TransferCore, JsError> {
        if registered.len() != template.len() {
            return Err(JsError::new("TransferCore: the registered template must have the template's vertices"));
        }
        let src = TriMesh::from_flat(template, template_tri).map_err(|e| JsError::new(&format!("template: {e}")))?;
        let reg = TriMesh { pos: dvecs(registered), tri: src.tri.clone() };
        let transfer = Transfer::new(&src, &reg.pos).map_err(|e| JsError::new(&e))?;
        let binding = crate::rigging::onto_mesh::bind(&reg, &dvecs(head), near, far);
        Ok(TransferCore { transfer, source: src.pos, binding, hold_below })
    }
    /// The registered template's displacement for one template target (x y z per template vertex).
    pub fn template_shape(&self, delta: &[f32]) -> Result<Vec<f32>, JsError> {
        expect_len("template_shape", delta.len(), self.source.len() * 3)?;
        let d = dvecs(delta);
        let hold: Vec<bool> = d.iter().map(|v| v.length() < self.hold_below).collect();
        let contacts = self.transfer.contacts(&self.source, &d);
        let out = self.transfer.shape(&self.source, &d, &hold, &contacts).map_err(|e| JsError::new(&e))?;
        Ok(flat(&out))
    }
    /// The head's displacement (x y z per head vertex) for a registered-template displacement;
    /// `naive` copies the nearest template vertex's instead of interpolating.
    pub fn carry(&self, template_delta: &[f32], naive: bool) -> Result<Vec<f32>, JsError> {
        expect_len("carry", template_delta.len(), self.source.len() * 3)?;
        let d = dvecs(template_delta);
        let mut out = vec![0.0f32; self.binding.weight.len() * 3];
        if naive {
            self.binding.copy_nearest(&d, &mut out);
        } else {
            self.binding.carry(&d, &mut out);
        }
        Ok(out)
    }
    /// Per head vertex, how much the template moves it (0 … 1).
    pub fn weights(&self) -> Vec<f32> {
        self.binding.weight.iter().map(|&w| w as f32).collect()
    }
}

/// Pushes displaced vertices (`rest`, `delta`: x y z per vertex) that end inside the sphere
/// (`center`, `radius`) back out to `radius + margin`; returns the delta and how many moved.
#[wasm_bindgen]
pub fn keep_outside_sphere(rest: &[f32], delta: &mut [f32], center: &[f32], radius: f64, margin: f64) -> Result<usize, JsError> {
    expect_len("keep_outside_sphere", delta.len(), rest.len())?;
    expect_len("keep_outside_sphere center", center.len(), 3)?;
    let c = DVec3::new(center[0] as f64, center[1] as f64, center[2] as f64);
    Ok(crate::rigging::onto_mesh::keep_outside(&dvecs(rest), delta, c, radius, margin))
}

/// Personalised targets from examples (see `rigging::personalise`): `prior` is `k` targets of
/// `len` values one after another, `examples` `m` deltas of `len`, `weights` m × k (refined in
/// place). With the mesh (`rest`: x y z per vertex, `triangles`), step 1 runs in
/// deformation-gradient space; with both empty, per vertex. Returns the k targets one after another.
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn personalise_targets(prior: &[f32], k: usize, examples: &[f32], m: usize, weights: &mut [f64], prior_weight: f64, keep_weights: f64, rounds: usize, kappa: f64, theta: f64, amplitude: bool, linear: bool, rest: &[f32], triangles: &[u32]) -> Result<Vec<f32>, JsError> {
    if k == 0 || m == 0 || prior.len() % k != 0 || examples.len() != m * (prior.len() / k) || weights.len() != m * k {
        return Err(JsError::new("personalise_targets: array sizes do not match"));
    }
    let len = prior.len() / k;
    let p: Vec<Vec<f32>> = prior.chunks_exact(len).map(|c| c.to_vec()).collect();
    let e: Vec<Vec<f32>> = examples.chunks_exact(len).map(|c| c.to_vec()).collect();
    let mut w: Vec<Vec<f64>> = weights.chunks_exact(k).map(|c| c.to_vec()).collect();
    let o = crate::rigging::personalise::PersonaliseOptions { prior: prior_weight, keep_weights, rounds, kappa, theta, amplitude, linear };
    let b = if triangles.is_empty() {
        crate::rigging::personalise::personalise(&p, &e, &mut w, &o)
    } else {
        expect_len("personalise_targets rest", rest.len(), len)?;
        let mesh = TriMesh::from_flat(rest, triangles).map_err(|e| JsError::new(&e))?;
        crate::rigging::personalise::personalise_gradients(&mesh.tri, &mesh.pos, &p, &e, &mut w, &o)
    }
    .map_err(|e| JsError::new(&e))?;
    for (j, row) in w.iter().enumerate() {
        weights[j * k..(j + 1) * k].copy_from_slice(row);
    }
    Ok(b.concat())
}
