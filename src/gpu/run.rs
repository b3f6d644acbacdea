//! Pipelines, buffers and the passes of one frame: upload, dispatch and
//! readback, each a separate step so that benches can time them apart.

use super::layout::{Params, Reduce};
use super::{Gpu, GpuError, GpuOutput};
use crate::raster::colour::Planes;
use crate::raster::fields::{FieldParams, Fields};
use crate::raster::fit::Kernels;
use crate::raster::gradient::Gradient;
use crate::raster::guidance::GuidanceField;
use crate::raster::ridge::Ridges;
use std::borrow::Cow;
use wgpu::util::DeviceExt;
use wgpu::{BindGroup, Buffer, BufferUsages, ComputePipeline, Device};

/// How long a read waits for its staging buffers to map after the queue is
/// idle: a bound, so a device that never answers is an error, not a hang.
const MAP_WAIT: std::time::Duration = std::time::Duration::from_secs(30);

/// The fixed-point step of the likelihood accumulator (see
/// `shaders/fit_splat.wgsl`): 2⁻²⁶, so that a u32 holds sums below 64.
pub const ACC_STEP: f32 = 1.0 / (1u32 << 26) as f32;

/// Side of the square workgroups of the per-pixel passes.
const TILE: u32 = 16;
/// Workgroups of the first reduction pass, and lanes of each (reduce.wgsl).
const REDUCE_GROUPS: u32 = 256;

/// Slots of the ranges buffer.
const SLOT_NORM: u32 = 0;
const SLOT_L: u32 = 1;
const SLOT_MAG: u32 = 4;
const SLOTS: u64 = 5;

const COMMON: &str = include_str!("../../shaders/common.wgsl");

/// The compiled compute pipelines.
pub(super) struct Pipelines {
    sobel: ComputePipeline,
    sobel_colour: ComputePipeline,
    split: ComputePipeline,
    partial: ComputePipeline,
    finish: ComputePipeline,
    guide: ComputePipeline,
    fit_splat: ComputePipeline,
    resolve: ComputePipeline,
    normalise: ComputePipeline,
    ridges: ComputePipeline,
}

fn pipeline(device: &Device, source: &str, entry: &str) -> ComputePipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(entry),
        source: wgpu::ShaderSource::Wgsl(Cow::Owned(format!("{COMMON}\n{source}"))),
    });
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module: &module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    })
}

impl Pipelines {
    pub(super) fn new(device: &Device) -> Pipelines {
        let gradient = include_str!("../../shaders/gradient.wgsl");
        let reduce = include_str!("../../shaders/reduce.wgsl");
        Pipelines {
            sobel: pipeline(device, gradient, "sobel"),
            sobel_colour: pipeline(device, gradient, "sobel_colour"),
            split: pipeline(
                device,
                include_str!("../../shaders/gradient_split.wgsl"),
                "split",
            ),
            partial: pipeline(device, reduce, "partial"),
            finish: pipeline(device, reduce, "finish"),
            guide: pipeline(device, include_str!("../../shaders/guidance.wgsl"), "guide"),
            fit_splat: pipeline(
                device,
                include_str!("../../shaders/fit_splat.wgsl"),
                "fit_splat",
            ),
            resolve: pipeline(device, include_str!("../../shaders/fields.wgsl"), "resolve"),
            normalise: pipeline(
                device,
                include_str!("../../shaders/normalise.wgsl"),
                "normalise",
            ),
            ridges: pipeline(device, include_str!("../../shaders/ridge.wgsl"), "ridges"),
        }
    }
}

/// One reduction: its uniform and the bind groups of its two passes.
struct Reduction {
    partial: BindGroup,
    finish: BindGroup,
    _uniform: Buffer,
}

/// The CIELAB planes of a frame and the bind group of the colour gradient
/// pass, made when a frame first gets colour.
struct Lab {
    planes: [Buffer; 3],
    group: BindGroup,
}

/// The buffers and bind groups of one image size and kernel pair, kept
/// between runs.
pub struct Frame {
    width: u32,
    height: u32,
    params: Params,
    field_params: FieldParams,
    lum: Buffer,
    /// The CIELAB planes, allocated by the first upload that has them.
    lab: Option<Lab>,
    /// Whether the last upload had CIELAB planes (the colour gradient).
    colour: bool,
    dir: Buffer,
    mag: Buffer,
    e_small: Buffer,
    e_large: Buffer,
    acc: Buffer,
    likelihood: Buffer,
    blur: Buffer,
    scale: Buffer,
    /// The ridge flags.
    is_ridge: Buffer,
    /// The raw gradient, reused for the ridge normals.
    raw: Buffer,
    /// The gradient norms, reused for the ridge offsets.
    norm: Buffer,
    guide_weight: Buffer,
    guide_normal: Buffer,
    groups: [BindGroup; 7],
    uniform: Buffer,
    /// Mapped-readable copies of what `read` reads back, in its order.
    staging: Vec<Buffer>,
    _offsets: Buffer,
    _partials: Buffer,
    reduce_norm: Reduction,
    reduce_mag: Reduction,
    reduce_likelihood: Reduction,
    guided: bool,
}

fn storage(device: &Device, label: &str, size: u64, extra: BufferUsages) -> Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16),
        usage: BufferUsages::STORAGE | extra,
        mapped_at_creation: false,
    })
}

fn bind(device: &Device, pipeline: &ComputePipeline, buffers: &[(u32, &Buffer)]) -> BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|&(binding, b)| wgpu::BindGroupEntry {
            binding,
            resource: b.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    })
}

impl Gpu {
    /// Checks that a `width`×`height` image fits the device's limits, and
    /// says which limit it breaks if not.
    pub fn check_limits(&self, width: usize, height: usize) -> Result<(), GpuError> {
        let l = &self.limits;
        let n = width as u64 * height as u64;
        let largest = n * 8; // vec2<f32> per pixel
        let max_binding = l.max_storage_buffer_binding_size;
        let too = |what: &str, need: u64, have: u64| {
            GpuError::new(format!(
                "{}×{} is too large for {} ({what} {need} > {have})",
                width, height, self.info.name
            ))
        };
        if largest > l.max_buffer_size {
            return Err(too("max_buffer_size", largest, l.max_buffer_size));
        }
        if largest > max_binding {
            return Err(too("max_storage_buffer_binding_size", largest, max_binding));
        }
        let groups = (width.max(height) as u64).div_ceil(u64::from(TILE));
        let max_groups = u64::from(l.max_compute_workgroups_per_dimension);
        if groups > max_groups {
            return Err(too(
                "max_compute_workgroups_per_dimension",
                groups,
                max_groups,
            ));
        }
        if n >= u64::from(u32::MAX) {
            return Err(too("pixels", n, u64::from(u32::MAX)));
        }
        if l.max_compute_invocations_per_workgroup < TILE * TILE
            || l.max_compute_workgroup_size_x < REDUCE_GROUPS
            || l.max_storage_buffers_per_shader_stage < 6
        {
            return Err(GpuError::new(format!(
                "{}: compute limits below what the shaders need",
                self.info.name
            )));
        }
        Ok(())
    }

    /// Allocates the buffers of a `width`×`height` frame with kernels `fp`.
    pub fn frame(&self, width: usize, height: usize, fp: &FieldParams) -> Result<Frame, GpuError> {
        if width == 0 || height == 0 {
            return Err(GpuError::new("an empty image has nothing to compute"));
        }
        self.check_limits(width, height)?;
        let d = &self.device;
        let p = &self.pipelines;
        let n = (width * height) as u64;
        let kernels = Kernels::new(fp.small_kernel, fp.large_kernel, width);
        let offsets: Vec<[i32; 2]> = kernels.offsets().collect();
        let params = Params {
            width: width as u32,
            height: height as u32,
            small_count: kernels.small_len() as u32,
            large_count: kernels.len() as u32,
            small_radius: kernels.small_radius,
            large_radius: kernels.large_radius,
            ridge_low: 0.0,
            acc_step: ACC_STEP,
        };
        let uniform = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: bytemuck::bytes_of(&params),
            usage: BufferUsages::UNIFORM | BufferUsages::COPY_DST,
        });
        let offsets = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("offsets"),
            contents: bytemuck::cast_slice(&offsets),
            usage: BufferUsages::STORAGE,
        });
        let dst = BufferUsages::COPY_DST;
        let src = BufferUsages::COPY_SRC;
        let lum = storage(d, "lum", n * 4, dst);
        let is_ridge = storage(d, "is_ridge", n * 4, src);
        let raw = storage(d, "raw", n * 8, src);
        let norm = storage(d, "norm", n * 4, src);
        let dir = storage(d, "dir", n * 8, src);
        let mag = storage(d, "mag", n * 4, src);
        let e_small = storage(d, "e_small", n * 4, src);
        let e_large = storage(d, "e_large", n * 4, src);
        let acc = storage(d, "acc", n * 4, dst);
        let likelihood = storage(d, "likelihood", n * 4, src);
        let blur = storage(d, "blur", n * 4, src);
        let scale = storage(d, "scale", n * 4, src);
        let guide_weight = storage(d, "guide_weight", n * 4, dst);
        let guide_normal = storage(d, "guide_normal", n * 8, dst);
        let partials = storage(
            d,
            "partials",
            u64::from(REDUCE_GROUPS) * 8,
            BufferUsages::empty(),
        );
        let ranges = storage(d, "ranges", SLOTS * 8, src);
        let u = &uniform;
        let groups = [
            bind(d, &p.sobel, &[(0, u), (1, &lum), (2, &raw), (3, &norm)]),
            bind(
                d,
                &p.split,
                &[
                    (0, u),
                    (1, &raw),
                    (2, &norm),
                    (3, &ranges),
                    (4, &dir),
                    (5, &mag),
                ],
            ),
            bind(
                d,
                &p.guide,
                &[
                    (0, u),
                    (1, &guide_weight),
                    (2, &guide_normal),
                    (3, &ranges),
                    (4, &dir),
                    (5, &mag),
                ],
            ),
            bind(
                d,
                &p.fit_splat,
                &[
                    (0, u),
                    (1, &dir),
                    (2, &mag),
                    (3, &offsets),
                    (4, &e_small),
                    (5, &e_large),
                    (6, &acc),
                ],
            ),
            bind(
                d,
                &p.resolve,
                &[
                    (0, u),
                    (1, &acc),
                    (2, &e_small),
                    (3, &e_large),
                    (4, &likelihood),
                    (5, &blur),
                    (6, &scale),
                ],
            ),
            bind(
                d,
                &p.normalise,
                &[
                    (0, u),
                    (1, &ranges),
                    (2, &likelihood),
                    (3, &blur),
                    (4, &scale),
                ],
            ),
            // The ridge test writes its normals over raw and its offsets
            // over norm, which the next dispatch's first pass rewrites.
            bind(
                d,
                &p.ridges,
                &[
                    (0, u),
                    (1, &likelihood),
                    (2, &is_ridge),
                    (3, &raw),
                    (4, &norm),
                ],
            ),
        ];
        let reduction = |values: &Buffer, slot: u32| {
            let r = Reduce {
                count: n as u32,
                slot,
                pad0: 0,
                pad1: 0,
            };
            let ub = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("reduce"),
                contents: bytemuck::bytes_of(&r),
                usage: BufferUsages::UNIFORM,
            });
            Reduction {
                partial: bind(d, &p.partial, &[(0, &ub), (1, values), (2, &partials)]),
                finish: bind(d, &p.finish, &[(0, &ub), (2, &partials), (3, &ranges)]),
                _uniform: ub,
            }
        };
        // Readback copies, made once: dir, mag, E_d, E_b, L, b, f, then the
        // ridge flags, normals and offsets.
        let staging = [8, 4, 4, 4, 4, 4, 4, 4, 8, 4]
            .iter()
            .map(|&bytes| {
                d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("staging"),
                    size: (n * bytes).max(16),
                    usage: BufferUsages::MAP_READ | BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            })
            .collect();
        let reduce_norm = reduction(&norm, SLOT_NORM);
        let reduce_mag = reduction(&mag, SLOT_MAG);
        // Only L is min–max normalised; b and f are absolute (`fields`).
        let reduce_likelihood = reduction(&likelihood, SLOT_L);
        let frame = Frame {
            width: width as u32,
            height: height as u32,
            params,
            field_params: *fp,
            lum,
            lab: None,
            colour: false,
            is_ridge,
            dir,
            mag,
            e_small,
            e_large,
            acc,
            likelihood,
            blur,
            scale,
            raw,
            norm,
            guide_weight,
            guide_normal,
            groups,
            reduce_norm,
            reduce_mag,
            reduce_likelihood,
            guided: false,
            uniform,
            staging,
            _offsets: offsets,
            _partials: partials,
        };
        self.wait()?;
        Ok(frame)
    }

    /// The three CIELAB plane buffers of a `width`×`height` frame and the
    /// bind group of the colour gradient pass over them.
    fn lab_buffers(
        &self,
        width: u32,
        height: u32,
        uniform: &Buffer,
        raw: &Buffer,
        norm: &Buffer,
    ) -> Lab {
        let d = &self.device;
        let n = u64::from(width) * u64::from(height);
        let dst = BufferUsages::COPY_DST;
        let planes = [
            storage(d, "lab_l", n * 4, dst),
            storage(d, "lab_a", n * 4, dst),
            storage(d, "lab_b", n * 4, dst),
        ];
        let group = bind(
            d,
            &self.pipelines.sobel_colour,
            &[
                (0, uniform),
                (2, raw),
                (3, norm),
                (4, &planes[0]),
                (5, &planes[1]),
                (6, &planes[2]),
            ],
        );
        Lab { planes, group }
    }

    /// Uploads the planes of a frame (luminance, and CIELAB where the
    /// gradient is a colour one: then the dispatch takes the colour
    /// gradient), the guidance field if any, and T_l for the ridge test.
    /// The frame's CIELAB buffers are allocated by the first upload that
    /// has CIELAB planes, and kept.
    pub fn upload(
        &self,
        frame: &mut Frame,
        planes: &Planes,
        guide: Option<&GuidanceField>,
        ridge_low: f32,
    ) -> Result<(), GpuError> {
        let n = (frame.width * frame.height) as usize;
        if planes.luminance.len() != n {
            return Err(GpuError::new("luminance does not match the frame's size"));
        }
        if let Some(lab) = planes.colour() {
            if lab.iter().any(|c| c.len() != n) {
                return Err(GpuError::new("CIELAB planes do not match the frame's size"));
            }
        }
        self.queue
            .write_buffer(&frame.lum, 0, bytemuck::cast_slice(&planes.luminance));
        frame.colour = false;
        if let Some(lab) = planes.colour() {
            let buffers = frame.lab.get_or_insert_with(|| {
                self.lab_buffers(
                    frame.width,
                    frame.height,
                    &frame.uniform,
                    &frame.raw,
                    &frame.norm,
                )
            });
            for (buffer, plane) in buffers.planes.iter().zip(lab) {
                self.queue
                    .write_buffer(buffer, 0, bytemuck::cast_slice(plane));
            }
            frame.colour = true;
        }
        frame.guided = false;
        if let Some(g) = guide {
            if g.weight.len() != n || g.normal.len() != n {
                return Err(GpuError::new("guidance does not match the frame's size"));
            }
            self.queue
                .write_buffer(&frame.guide_weight, 0, bytemuck::cast_slice(&g.weight));
            self.queue
                .write_buffer(&frame.guide_normal, 0, bytemuck::cast_slice(&g.normal));
            frame.guided = true;
        }
        frame.params.ridge_low = ridge_low;
        self.queue
            .write_buffer(&frame.uniform, 0, bytemuck::bytes_of(&frame.params));
        self.queue.submit([]);
        self.wait()
    }

    /// Runs every pass of a frame on what was uploaded and waits for it;
    /// with `ridges`, the ridge test too.
    pub fn dispatch(&self, frame: &Frame, ridges: bool) -> Result<(), GpuError> {
        let p = &self.pipelines;
        let mut enc = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        enc.clear_buffer(&frame.acc, 0, None);
        let grid = (frame.width.div_ceil(TILE), frame.height.div_ceil(TILE));
        let pass = |enc: &mut wgpu::CommandEncoder,
                    pipe: &ComputePipeline,
                    bg: &BindGroup,
                    g: (u32, u32)| {
            let mut cp = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: None,
                timestamp_writes: None,
            });
            cp.set_pipeline(pipe);
            cp.set_bind_group(0, bg, &[]);
            cp.dispatch_workgroups(g.0, g.1, 1);
        };
        let reduce = |enc: &mut wgpu::CommandEncoder, r: &Reduction| {
            pass(enc, &p.partial, &r.partial, (REDUCE_GROUPS, 1));
            pass(enc, &p.finish, &r.finish, (1, 1));
        };
        let g = &frame.groups;
        match (&frame.lab, frame.colour) {
            (Some(lab), true) => pass(&mut enc, &p.sobel_colour, &lab.group, grid),
            _ => pass(&mut enc, &p.sobel, &g[0], grid),
        }
        reduce(&mut enc, &frame.reduce_norm);
        pass(&mut enc, &p.split, &g[1], grid);
        if frame.guided {
            reduce(&mut enc, &frame.reduce_mag);
            pass(&mut enc, &p.guide, &g[2], grid); // eqs. (12)–(13)
        }
        pass(&mut enc, &p.fit_splat, &g[3], grid); // eqs. (1)–(3), (7)–(9)
        pass(&mut enc, &p.resolve, &g[4], grid); // eqs. (6), (9), (10)
        reduce(&mut enc, &frame.reduce_likelihood);
        pass(&mut enc, &p.normalise, &g[5], grid);
        if ridges {
            pass(&mut enc, &p.ridges, &g[6], grid);
        }
        self.queue.submit([enc.finish()]);
        self.wait()
    }

    /// Waits for each of `count` map callbacks on `rx` itself, polling the
    /// device meanwhile, for at most [`MAP_WAIT`]: whether buffer `k`
    /// mapped. The device is shared by every thread of the process
    /// (`Gpu::shared`), and a poll on another thread may fire this read's
    /// callbacks after this thread's own poll has returned, so what has
    /// arrived when `wait` returns is not yet all there is.
    fn wait_for_maps(
        &self,
        rx: &std::sync::mpsc::Receiver<(usize, bool)>,
        count: usize,
    ) -> Vec<bool> {
        use std::sync::mpsc::RecvTimeoutError;
        let mut mapped = vec![false; count];
        let mut pending = count;
        let deadline = std::time::Instant::now() + MAP_WAIT;
        while pending > 0 {
            match rx.recv_timeout(std::time::Duration::from_millis(20)) {
                Ok((k, ok)) => {
                    mapped[k] = ok;
                    pending -= 1;
                }
                // Every callback has run or was dropped unrun.
                Err(RecvTimeoutError::Disconnected) => break,
                Err(RecvTimeoutError::Timeout) => {
                    if std::time::Instant::now() >= deadline {
                        break;
                    }
                    let _ = self.device.poll(wgpu::PollType::Poll);
                }
            }
        }
        mapped
    }

    /// Reads a dispatched frame back into the CPU's types.
    pub fn read(&self, frame: &Frame, ridges: bool) -> Result<GpuOutput, GpuError> {
        let n = (frame.width * frame.height) as u64;
        let mut sources: Vec<(&Buffer, u64)> = vec![
            (&frame.dir, n * 8),
            (&frame.mag, n * 4),
            (&frame.e_small, n * 4),
            (&frame.e_large, n * 4),
            (&frame.likelihood, n * 4),
            (&frame.blur, n * 4),
            (&frame.scale, n * 4),
        ];
        if ridges {
            sources.extend([
                (&frame.is_ridge, n * 4),
                (&frame.raw, n * 8),
                (&frame.norm, n * 4),
            ]);
        }
        let mut enc = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        let staging = &frame.staging[..sources.len()];
        for (&(b, size), s) in sources.iter().zip(staging) {
            enc.copy_buffer_to_buffer(b, 0, s, 0, size);
        }
        self.queue.submit([enc.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        for (k, (s, &(_, size))) in staging.iter().zip(&sources).enumerate() {
            let tx = tx.clone();
            s.slice(..size).map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send((k, r.is_ok()));
            });
        }
        drop(tx);
        let waited = self.wait();
        let mapped = self.wait_for_maps(&rx, staging.len());
        // Copy out what mapped, and unmap it all, so that the frame's next
        // read finds its staging buffers free whatever happened here.
        let mut data: Vec<Vec<u8>> = Vec::with_capacity(staging.len());
        for ((s, &(_, size)), &ok) in staging.iter().zip(&sources).zip(&mapped) {
            if ok {
                data.push(match s.slice(..size).get_mapped_range() {
                    Ok(view) => view.to_vec(),
                    Err(_) => Vec::new(),
                });
                s.unmap();
            }
        }
        waited?;
        if data.len() != sources.len()
            || data
                .iter()
                .zip(&sources)
                .any(|(d, s)| d.len() as u64 != s.1)
        {
            return Err(GpuError::new(format!(
                "{}: reading back: a staging buffer did not map",
                self.info.name
            )));
        }
        let f32s = |bytes: Vec<u8>| -> Vec<f32> { bytemuck::pod_collect_to_vec(&bytes) };
        let pairs = |bytes: Vec<u8>| -> Vec<[f32; 2]> { bytemuck::pod_collect_to_vec(&bytes) };
        let (w, h) = (frame.width as usize, frame.height as usize);
        let ridges = if ridges {
            let offset = f32s(data.pop().unwrap_or_default());
            let normal = pairs(data.pop().unwrap_or_default());
            let flags: Vec<u32> = bytemuck::pod_collect_to_vec(&data.pop().unwrap_or_default());
            Some(Ridges {
                width: w,
                height: h,
                is_ridge: flags.iter().map(|&f| f != 0).collect(),
                normal,
                offset,
            })
        } else {
            None
        };
        let mut it = data.into_iter();
        let mut next = || it.next().unwrap_or_default();
        let dir = pairs(next());
        let mag = f32s(next());
        let error_small = f32s(next());
        let error_large = f32s(next());
        let likelihood = f32s(next());
        let blurriness = f32s(next());
        let feature_scale = f32s(next());
        Ok(GpuOutput {
            gradient: Gradient {
                width: w,
                height: h,
                dir,
                mag,
            },
            fields: Fields {
                width: w,
                height: h,
                likelihood,
                blurriness,
                feature_scale,
                error_small,
                error_large,
            },
            ridges,
        })
    }

    /// The whole GPU stage for one image: its planes (row-major,
    /// `width`×`height`; the colour gradient where they hold CIELAB, else
    /// the luminance's Sobel gradient) to gradient, fields and, with
    /// `ridge_low`, ridges. The frame's buffers are kept for the next call
    /// of the same size.
    pub fn compute(
        &self,
        planes: &Planes,
        width: usize,
        height: usize,
        fp: &FieldParams,
        guide: Option<&GuidanceField>,
        ridge_low: Option<f32>,
    ) -> Result<GpuOutput, GpuError> {
        let mut warm = self
            .warm
            .lock()
            .map_err(|_| GpuError::new("the GPU state was poisoned by an earlier failure"))?;
        let reuse = warm.as_ref().is_some_and(|f| {
            (f.width as usize, f.height as usize) == (width, height) && f.field_params == *fp
        });
        if !reuse {
            *warm = None;
            *warm = Some(self.frame(width, height, fp)?);
        }
        let Some(frame) = warm.as_mut() else {
            return Err(GpuError::new("no frame"));
        };
        let ridges = ridge_low.is_some();
        self.upload(frame, planes, guide, ridge_low.unwrap_or(0.0))?;
        self.dispatch(frame, ridges)?;
        self.read(frame, ridges)
    }
}
