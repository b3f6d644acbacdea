//! The PDF writer: one page at the physical size, vector outlines filled
//! with opacity through shared graphics states, and the SVG's layers as
//! optional content groups (`source` and `centerlines` off by default).
//!
//! Written with pdf-writer rather than printpdf: printpdf names its
//! graphics states, fonts and layers with random strings (so identical input
//! would not give identical bytes), while pdf-writer lets every object,
//! name and number be chosen here.

use super::page::{Placement, MM_PER_INCH};
use super::pdf_content::{zlib, PageContent};
use super::pdf_path::{length, UNITS_PER_PX};
use super::plot::Plan;
use super::raster::{texture_factor, PAPER_SHADE};
use super::OutputOptions;
use crate::style::{Mark, Style, Texture};
use crate::vocabulary::Layer;
use crate::{Drawing, Error, LineKind, PartLayers, Result, SourceImage};
use pdf_writer::types::{BlendMode, LineCapStyle, LineJoinStyle};
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, TextStr};
use std::collections::BTreeSet;

/// Points per mm.
const PT_PER_MM: f64 = 72.0 / MM_PER_INCH;

/// How fill colours are written.
#[derive(Clone, Copy)]
pub(super) struct Colours {
    /// CMYK fills and strokes (greys as K only), else RGB.
    pub(super) cmyk: bool,
}

impl Colours {
    /// RGB bytes to CMYK with all of the grey in K: pure greys and black
    /// come out as K only.
    fn cmyk(c: [u8; 3]) -> [f32; 4] {
        let [r, g, b] = c.map(|v| f32::from(v) / 255.0);
        let k = 1.0 - r.max(g).max(b);
        if k >= 1.0 {
            return [0.0, 0.0, 0.0, 1.0];
        }
        let f = |v: f32| ((1.0 - v - k) / (1.0 - k)).max(0.0);
        [f(r), f(g), f(b), k]
    }

    fn fill(self, content: &mut Content, c: [u8; 3]) {
        if self.cmyk {
            let [c, m, y, k] = Colours::cmyk(c);
            content.set_fill_cmyk(c, m, y, k);
        } else {
            let [r, g, b] = c.map(|v| f32::from(v) / 255.0);
            content.set_fill_rgb(r, g, b);
        }
    }

    pub(super) fn stroke(self, content: &mut Content, c: [u8; 3]) {
        if self.cmyk {
            let [c, m, y, k] = Colours::cmyk(c);
            content.set_stroke_cmyk(c, m, y, k);
        } else {
            let [r, g, b] = c.map(|v| f32::from(v) / 255.0);
            content.set_stroke_rgb(r, g, b);
        }
    }
}

/// An opacity as the index (0..=255) of its shared graphics state.
pub(super) fn alpha_index(opacity: f64) -> u8 {
    (opacity.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The name of opacity index `i`'s graphics state, `a0` to `a255`, made
/// without a heap allocation (it is written before most outlines).
pub(super) struct AlphaName {
    bytes: [u8; 4],
    len: usize,
}

impl AlphaName {
    pub(super) fn new(i: u8) -> AlphaName {
        let mut bytes = *b"a000";
        let mut buffer = itoa::Buffer::new();
        let digits = buffer.format(i).as_bytes();
        bytes[1..=digits.len()].copy_from_slice(digits);
        AlphaName {
            bytes,
            len: 1 + digits.len(),
        }
    }

    pub(super) fn as_bytes(&self) -> &[u8] {
        &self.bytes[..self.len]
    }
}

/// Opens a layer of paths: saves the graphics state and scales user space
/// to hundredths of a canvas pixel ([`UNITS_PER_PX`]); [`end_paths`]
/// restores it, so that the layers outside (paper, source) keep canvas
/// pixels.
fn begin_paths(content: &mut Content) {
    let s = (1.0 / UNITS_PER_PX) as f32;
    content.save_state();
    content.transform([s, 0.0, 0.0, s, 0.0, 0.0]);
}

/// Closes what [`begin_paths`] opened.
fn end_paths(content: &mut Content) {
    content.restore_state();
}

/// The layers, in SVG order ([`Layer::ALL`]; `hidden` only where there are
/// hidden strokes, `paper` only with a paper to show).
fn layers(drawing: &Drawing, paper: bool) -> Vec<Layer> {
    let hidden = drawing.strokes.iter().any(|s| !s.visible);
    Layer::ALL
        .into_iter()
        .filter(|&l| hidden || l != Layer::Hidden)
        .filter(|&l| paper || l != Layer::Paper)
        .collect()
}

/// The style's paper grain as an 8-bit grey image and the opacity it is
/// multiplied onto the paper with ([`PAPER_SHADE`] × strength), as in the
/// SVG's paper layer; `None` without grain (or for a pen plotter).
fn paper_grain(style: &Style, textured: bool) -> Option<(&Texture, f32)> {
    let strength = style.spec.texture.grain_strength;
    let grain = style
        .grain
        .as_deref()
        .filter(|_| textured && strength > 0.0)?;
    Some((grain, PAPER_SHADE * strength as f32))
}

/// The source as 8-bit CMYK, the greys in K ([`Colours::cmyk`]).
fn rgb_to_cmyk(rgb: &[u8]) -> Vec<u8> {
    rgb.chunks_exact(3)
        .flat_map(|p| Colours::cmyk([p[0], p[1], p[2]]).map(|v| (v * 255.0).round() as u8))
        .collect()
}

/// The source image as 8-bit RGB, if there is one that decodes.
fn source_rgb(drawing: &Drawing) -> Option<(u32, u32, Vec<u8>)> {
    let SourceImage::Encoded { bytes, .. } = &drawing.source else {
        return None;
    };
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .ok()?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(1 << 30);
    reader.limits(limits);
    let img = reader.decode().ok()?.to_rgb8();
    Some((img.width(), img.height(), img.into_raw()))
}

/// Writes the PDF bytes of `drawing`'s `marks` (or the pen `plan`) on
/// `placement`'s page; with `parts`, each part of `lines`, `hidden` and
/// `centerlines` is an optional content group nested in its layer's.
pub fn write(
    drawing: &Drawing,
    parts: Option<&PartLayers>,
    marks: &[Vec<Mark>],
    plan: Option<&Plan>,
    placement: &Placement,
    options: &OutputOptions,
) -> Result<Vec<u8>> {
    let colours = Colours { cmyk: options.cmyk };
    let (pw, ph) = (
        (placement.page_width * PT_PER_MM) as f32,
        (placement.page_height * PT_PER_MM) as f32,
    );
    if !(pw.is_finite()
        && ph.is_finite()
        && pw >= 1.0
        && ph >= 1.0
        && pw <= 14_400.0
        && ph <= 14_400.0)
    {
        return Err(Error::BadParameter(format!(
            "a PDF page of {:.0}×{:.0} mm is out of range (at most 5080 mm a side)",
            placement.page_width, placement.page_height
        )));
    }
    let k = (placement.mm_per_px * PT_PER_MM) as f32;
    let (left, top) = (
        (placement.left * PT_PER_MM) as f32,
        (placement.top * PT_PER_MM) as f32,
    );
    let style = &options.style;
    let textured = plan.is_none();
    let grain = paper_grain(style, textured);
    let layer_list = layers(drawing, style.paper != [255; 3] || grain.is_some());
    // The stroke texture's mean coverage, in every fill's opacity (as in the SVG).
    let texture = texture_factor(
        style.stroke_texture.as_deref().filter(|_| textured),
        style.spec.texture.stroke_strength,
    );
    let subs = sub_layers(drawing, parts, &layer_list, plan.is_some());
    let sub_count: usize = subs.iter().map(Vec::len).sum();
    let sub_ocg =
        |i: usize, j: usize| layer_list.len() + subs[..i].iter().map(Vec::len).sum::<usize>() + j;

    // Shared graphics states: one per distinct fill opacity.
    let mut alphas: BTreeSet<u8> = marks
        .iter()
        .flatten()
        .map(|m| alpha_index(m.opacity * texture))
        .collect();
    // The centre lines' opacities, without the texture factor (as in the SVG).
    alphas.extend(
        marks
            .iter()
            .filter_map(|ms| ms.first())
            .map(|m| alpha_index(m.opacity)),
    );
    alphas.insert(255);

    // The content in order; the outlines are written later, in parallel.
    let mut content = PageContent::new(colours);
    content.ops(|c| {
        c.transform([k, 0.0, 0.0, -k, left, ph - top]);
    });
    let source = source_rgb(drawing);
    for (i, layer) in layer_list.iter().enumerate() {
        let of_paths = matches!(layer, Layer::Lines | Layer::Hidden | Layer::Centerlines);
        content.ops(|c| {
            c.begin_marked_content_with_properties(Name(b"OC"))
                .properties_named(Name(format!("oc{i}").as_bytes()));
            if of_paths {
                begin_paths(c);
            }
        });
        if !subs[i].is_empty() {
            let parts = parts.unwrap_or_else(|| unreachable!("sub-layers come from parts"));
            let visible = *layer == Layer::Lines;
            if *layer == Layer::Centerlines {
                content.ops(|c| {
                    c.set_line_cap(LineCapStyle::RoundCap);
                    c.set_line_join(LineJoinStyle::RoundJoin);
                });
            }
            for (j, &(p, _)) in subs[i].iter().enumerate() {
                content.ops(|c| {
                    c.begin_marked_content_with_properties(Name(b"OC"))
                        .properties_named(Name(format!("oc{}", sub_ocg(i, j)).as_bytes()));
                });
                let only = Some((parts, p));
                if *layer == Layer::Centerlines {
                    centres(&mut content, drawing, marks, only);
                } else {
                    fills(
                        &mut content,
                        drawing,
                        marks,
                        visible,
                        only,
                        colours,
                        texture,
                    );
                }
                content.ops(|c| {
                    c.end_marked_content();
                });
            }
            content.ops(|c| {
                if of_paths {
                    end_paths(c);
                }
                c.end_marked_content();
            });
            continue;
        }
        match layer {
            Layer::Paper => {
                // The page in canvas units, as the SVG's paper layer.
                let [x, y, w, h] = placement.page_in_canvas().map(|v| v as f32);
                content.ops(|c| {
                    c.set_parameters(Name(AlphaName::new(255).as_bytes()));
                    colours.fill(c, style.paper);
                    c.rect(x, y, w, h);
                    c.fill_nonzero();
                });
                if grain.is_some() {
                    let t = style.spec.texture.grain_scale as f32;
                    content.ops(|c| {
                        c.save_state();
                        c.set_parameters(Name(b"grain"));
                        let mut ty = (y / t).floor() * t;
                        while ty < y + h {
                            let mut tx = (x / t).floor() * t;
                            while tx < x + w {
                                c.save_state();
                                c.transform([t, 0.0, 0.0, -t, tx, ty + t]);
                                c.x_object(Name(b"grain"));
                                c.restore_state();
                                tx += t;
                            }
                            ty += t;
                        }
                        c.restore_state();
                    });
                }
            }
            Layer::Source if source.is_some() => {
                let (w, h) = (drawing.width as f32, drawing.height as f32);
                content.ops(|c| {
                    c.save_state();
                    c.transform([w, 0.0, 0.0, -h, 0.0, h]);
                    c.x_object(Name(b"src"));
                    c.restore_state();
                });
            }
            Layer::Lines | Layer::Hidden => {
                let visible = *layer == Layer::Lines;
                match plan {
                    Some(plan) if visible => pens(&mut content, plan, colours),
                    _ => fills(
                        &mut content,
                        drawing,
                        marks,
                        visible,
                        None,
                        colours,
                        texture,
                    ),
                }
            }
            Layer::Centerlines => {
                content.ops(|c| {
                    c.set_line_cap(LineCapStyle::RoundCap);
                    c.set_line_join(LineJoinStyle::RoundJoin);
                });
                centres(&mut content, drawing, marks, None);
            }
            _ => {}
        }
        content.ops(|c| {
            if of_paths {
                end_paths(c);
            }
            c.end_marked_content();
        });
    }
    let streams = content.compress();

    // Room for the content streams and the objects around them, so that
    // the buffer is not copied as it grows.
    let mut pdf = Pdf::with_capacity(streams.iter().map(Vec::len).sum::<usize>() + (1 << 16));
    let catalog_id = Ref::new(1);
    let pages_id = Ref::new(2);
    let page_id = Ref::new(3);
    let info_id = Ref::new(5);
    let image_id = Ref::new(6);
    let first_content = 7;
    let content_ids: Vec<Ref> = (0..streams.len())
        .map(|i| Ref::new(first_content + i as i32))
        .collect();
    let first_ocg = first_content + streams.len() as i32;
    let ocg = |i: usize| Ref::new(first_ocg + i as i32);
    let first_gs = first_ocg + (layer_list.len() + sub_count) as i32;
    let gs_ids: Vec<(u8, Ref)> = alphas
        .iter()
        .enumerate()
        .map(|(i, &a)| (a, Ref::new(first_gs + i as i32)))
        .collect();
    let grain_image_id = Ref::new(first_gs + gs_ids.len() as i32);
    let grain_gs_id = Ref::new(first_gs + gs_ids.len() as i32 + 1);

    {
        let mut catalog = pdf.catalog(catalog_id);
        catalog.pages(pages_id);
        let mut props = catalog.insert(Name(b"OCProperties")).dict();
        props
            .insert(Name(b"OCGs"))
            .array()
            .items((0..layer_list.len() + sub_count).map(ocg));
        let mut d = props.insert(Name(b"D")).dict();
        d.pair(Name(b"Name"), TextStr("Layers"));
        {
            // A layer's part groups follow it as a nested array.
            let mut order = d.insert(Name(b"Order")).array();
            for i in 0..layer_list.len() {
                order.item(ocg(i));
                if !subs[i].is_empty() {
                    order
                        .push()
                        .array()
                        .items((0..subs[i].len()).map(|j| ocg(sub_ocg(i, j))));
                }
            }
        }
        d.insert(Name(b"OFF")).array().items(
            layer_list
                .iter()
                .enumerate()
                .filter(|(_, l)| !l.visible())
                .map(|(i, _)| ocg(i)),
        );
        d.finish();
        props.finish();
    }
    pdf.pages(pages_id).kids([page_id]).count(1);
    {
        let mut page = pdf.page(page_id);
        page.media_box(Rect::new(0.0, 0.0, pw, ph))
            .parent(pages_id)
            .insert(Name(b"Contents"))
            .array()
            .items(content_ids.iter().copied());
        let mut res = page.resources();
        {
            let mut g = res.ext_g_states();
            for (a, id) in &gs_ids {
                g.pair(Name(AlphaName::new(*a).as_bytes()), *id);
            }
            if grain.is_some() {
                g.pair(Name(b"grain"), grain_gs_id);
            }
        }
        {
            let mut p = res.insert(Name(b"Properties")).dict();
            for i in 0..layer_list.len() + sub_count {
                p.pair(Name(format!("oc{i}").as_bytes()), ocg(i));
            }
        }
        let mut x = res.x_objects();
        if source.is_some() {
            x.pair(Name(b"src"), image_id);
        }
        if grain.is_some() {
            x.pair(Name(b"grain"), grain_image_id);
        }
    }
    for (id, data) in content_ids.iter().zip(&streams) {
        pdf.stream(*id, data).filter(Filter::FlateDecode);
    }
    pdf.document_info(info_id)
        .producer(TextStr(concat!("fewlines ", env!("CARGO_PKG_VERSION"))))
        .title(TextStr(&drawing.provenance.source));
    if let Some((w, h, rgb)) = &source {
        // In a CMYK document the source is CMYK too (greys as K only).
        let pixels = if options.cmyk {
            rgb_to_cmyk(rgb)
        } else {
            rgb.clone()
        };
        // One stream, so one core. Deflated beside the content's chunks it
        // took 5 % off a 2048² PDF but raised a 512² PDF's peak memory by
        // 0.8 MB (BENCHMARKS.md, "Seventh pass"), so it waits for them.
        let data = zlib(&pixels, 1);
        let mut img = pdf.image_xobject(image_id, &data);
        img.filter(Filter::FlateDecode);
        img.width(*w as i32).height(*h as i32).bits_per_component(8);
        if options.cmyk {
            img.color_space().device_cmyk();
        } else {
            img.color_space().device_rgb();
        }
    }
    if let Some((texture, shade)) = grain {
        let data = zlib(&texture.data, 6);
        let mut img = pdf.image_xobject(grain_image_id, &data);
        img.filter(Filter::FlateDecode);
        img.width(texture.width as i32)
            .height(texture.height as i32)
            .bits_per_component(8);
        img.color_space().device_gray();
        img.finish();
        pdf.ext_graphics(grain_gs_id)
            .blend_mode(BlendMode::Multiply)
            .non_stroking_alpha(shade);
    }
    for (i, layer) in layer_list.iter().enumerate() {
        let mut o = pdf.indirect(ocg(i)).dict();
        o.pair(Name(b"Type"), Name(b"OCG"));
        o.pair(Name(b"Name"), TextStr(layer.label()));
    }
    for (i, list) in subs.iter().enumerate() {
        for (j, (_, name)) in list.iter().enumerate() {
            let mut o = pdf.indirect(ocg(sub_ocg(i, j))).dict();
            o.pair(Name(b"Type"), Name(b"OCG"));
            o.pair(Name(b"Name"), TextStr(name));
        }
    }
    for (a, id) in &gs_ids {
        let alpha = f32::from(*a) / 255.0;
        pdf.ext_graphics(*id)
            .non_stroking_alpha(alpha)
            .stroking_alpha(alpha);
    }
    Ok(pdf.finish())
}

/// The part groups of each layer in `layer_list`: (part, name) for every
/// part with strokes in that layer; none without parts, and none for
/// `lines` in plotter mode (the pens are its groups there).
fn sub_layers(
    drawing: &Drawing,
    parts: Option<&PartLayers>,
    layer_list: &[Layer],
    plotting: bool,
) -> Vec<Vec<(usize, String)>> {
    layer_list
        .iter()
        .map(|&layer| {
            let Some(parts) = parts else {
                return Vec::new();
            };
            let wanted = |k: usize| match layer {
                Layer::Lines => !plotting && drawing.strokes[k].visible,
                Layer::Hidden => !drawing.strokes[k].visible,
                Layer::Centerlines => true,
                _ => false,
            };
            let members: Vec<usize> = (0..drawing.strokes.len()).filter(|&k| wanted(k)).collect();
            (0..parts.names.len())
                .filter(|&p| !parts.members_of(p, &members).is_empty())
                .map(|p| (p, parts.names[p].clone()))
                .collect()
        })
        .collect()
}

/// The filled outlines of the visible (or hidden) marks, kind by kind as in
/// the SVG (of one part only, when `only` names one), with the colour and
/// opacity changes between them. (With a pen plan the visible strokes are
/// the pens' and never come here: `sub_layers` gives `lines` no parts.)
fn fills<'a>(
    content: &mut PageContent<'a>,
    drawing: &Drawing,
    marks: &'a [Vec<Mark>],
    visible: bool,
    only: Option<(&PartLayers, usize)>,
    colours: Colours,
    texture: f64,
) {
    let mut last: Option<([u8; 3], u8)> = None;
    for kind in LineKind::ALL {
        for (k, st) in drawing.strokes.iter().enumerate() {
            if st.kind != kind || st.visible != visible {
                continue;
            }
            if only.is_some_and(|(parts, p)| parts.of_stroke.get(k) != Some(&(p as u32))) {
                continue;
            }
            for m in &marks[k] {
                let a = alpha_index(m.opacity * texture);
                let colour_changed = last.map(|l| l.0) != Some(m.colour);
                let alpha_changed = last.map(|l| l.1) != Some(a);
                if colour_changed || alpha_changed {
                    content.ops(|c| {
                        if colour_changed {
                            colours.fill(c, m.colour);
                        }
                        if alpha_changed {
                            c.set_parameters(Name(AlphaName::new(a).as_bytes()));
                        }
                    });
                }
                last = Some((m.colour, a));
                content.fill(m);
            }
        }
    }
}

/// The centre line of every drawn stroke (of one part only, when `only`
/// names one), each in its first mark's opacity, colour and width.
fn centres<'a>(
    content: &mut PageContent<'a>,
    drawing: &'a Drawing,
    marks: &'a [Vec<Mark>],
    only: Option<(&PartLayers, usize)>,
) {
    for (k, (st, ms)) in drawing.strokes.iter().zip(marks).enumerate() {
        if only.is_some_and(|(parts, p)| parts.of_stroke.get(k) != Some(&(p as u32))) {
            continue;
        }
        if let Some(first) = ms.first() {
            content.centre(st, first);
        }
    }
}

/// The pen paths, stroked at each pen's width.
fn pens<'a>(content: &mut PageContent<'a>, plan: &'a Plan, colours: Colours) {
    content.ops(|c| {
        c.set_line_cap(LineCapStyle::RoundCap);
        c.set_line_join(LineJoinStyle::RoundJoin);
        c.set_parameters(Name(AlphaName::new(255).as_bytes()));
    });
    for pen in &plan.pens {
        content.ops(|c| {
            colours.stroke(c, pen.colour);
            c.set_line_width(length(pen.width));
        });
        for path in &pen.paths {
            content.stroke(&path.curve);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grey_and_black_are_k_only() {
        assert_eq!(Colours::cmyk([0, 0, 0]), [0.0, 0.0, 0.0, 1.0]);
        let [c, m, y, k] = Colours::cmyk([0x1a; 3]);
        assert_eq!((c, m, y), (0.0, 0.0, 0.0));
        assert!((k - (1.0 - 26.0 / 255.0)).abs() < 1e-6);
        let [c, _, _, k] = Colours::cmyk([0, 255, 255]);
        assert_eq!((c, k), (1.0, 0.0));
    }
}
