//! The report's energy section: the albedo table and chart, the lobe plot, reciprocity and Beckmann's
//! normalisation (the numbers come from [`super::energy`], gathered by [`super::report::run`]).

use std::path::{Path, PathBuf};

use glam::DVec3;

use super::report::{Stability, VIEW_ANGLES, write};
use crate::model::shading::Material;
use crate::model::shading::Reflection;
use crate::report::csv_line;
use crate::report::document::Document;
use crate::report::lines::{LineChart, Series};
use crate::report::plot::{self, colour};

impl Stability {
    pub(super) fn energy_section(&self, dir: &Path, doc: &mut Document) -> anyhow::Result<Vec<PathBuf>> {
        doc.heading(2, "Energy");
        doc.paragraph(
            "The directional albedo a(v) = ∫ f(l, v)(n·l) dω_l of each lobe per unit m_spec (Lambert: a white m_diff): \
             the share of uniform white light a white surface sends towards a viewer at the given angle from the \
             normal (the white furnace). Above 1 the model creates energy. Integrated on the CPU from the oracle's \
             formulas (`src/studies/stability/energy.rs`; ± the difference from the same rule at half the resolution). \
             `(n+8)/8π` rows rescale the normalised Blinn-Phong to that common approximation of its factor.",
        );
        let mut header = vec!["lobe".to_string()];
        header.extend(VIEW_ANGLES.iter().map(|a| format!("{a}°")));
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut rows = Vec::new();
        let mut csv_header = vec!["lobe".to_string()];
        csv_header.extend(VIEW_ANGLES.iter().flat_map(|a| [format!("albedo_{a}"), format!("error_{a}")]));
        let mut csv = csv_line(&csv_header.iter().map(String::as_str).collect::<Vec<_>>());
        for (lobe, values) in &self.albedo {
            let mut row = vec![lobe.label()];
            row.extend(values.iter().map(|e| format!("{:.4}", e.value)));
            rows.push(row);
            let mut line = vec![lobe.label()];
            line.extend(values.iter().flat_map(|e| [e.value.to_string(), e.error.to_string()]));
            csv += &csv_line(&line.iter().map(String::as_str).collect::<Vec<_>>());
            if lobe.reflection == Reflection::BlinnPhong && lobe.normalized {
                let n = f64::from(lobe.material.shininess);
                let common = (n + 8.0) / 8.0 / lobe.material.lobe_scale(Reflection::BlinnPhong);
                let mut row = vec![format!("blinn-phong (n+8)/8π, {}", lobe.parameter)];
                row.extend(values.iter().map(|e| format!("{:.4}", e.value * common)));
                rows.push(row);
            }
        }
        doc.table(&header_refs, rows);
        let mut written = vec![write(&dir.join("albedo.csv"), csv.as_bytes())?];
        written.extend(self.albedo_chart(dir)?);
        written.extend(lobe_chart(dir)?);
        doc.images(vec![
            ("albedo.svg".into(), "directional albedo vs view angle".into()),
            ("lobes.svg".into(), "lobes in the plane of incidence, light at 45°".into()),
        ]);
        doc.heading(3, "Reciprocity and normalisation");
        doc.paragraph(
            "Helmholtz reciprocity: the largest |f(l, v) − f(v, l)| ÷ max(f) over pseudo-random pairs of directions \
             at least 3° above the horizon (values below 1e-9 left out). The lecture's lobes divide by nothing that \
             would make them symmetric; their normalised forms are.",
        );
        let mut rows = Vec::new();
        let mut csv = csv_line(&["lobe", "reciprocity_error"]);
        for (lobe, e) in &self.reciprocity {
            rows.push(vec![lobe.label(), format!("{e:.1e}")]);
            csv += &csv_line(&[&lobe.label(), &e.to_string()]);
        }
        doc.table(&["lobe", "largest relative asymmetry"], rows);
        let rows = self
            .beckmann
            .iter()
            .map(|(m, e)| vec![m.to_string(), format!("{:.6}", e.value), format!("{:.1e}", e.error)])
            .collect();
        doc.paragraph("Beckmann's D, as docs/models.md claims, is normalised: ∫ D (n·h) dω = 1.");
        doc.table(&["m", "∫ D (n·h) dω", "± estimate"], rows);
        written.push(write(&dir.join("reciprocity.csv"), csv.as_bytes())?);
        Ok(written)
    }

    fn albedo_chart(&self, dir: &Path) -> anyhow::Result<[PathBuf; 2]> {
        let series = self
            .albedo_curves
            .iter()
            .enumerate()
            .map(|(k, (lobe, curve))| Series {
                label: lobe.label(),
                colour: PALETTE[k % PALETTE.len()],
                dashed: lobe.normalized,
                points: curve.clone(),
            })
            .collect();
        let chart = LineChart {
            title: "Directional albedo (the white furnace); dashed: energy-normalised".into(),
            x_label: "view angle from the normal, degrees".into(),
            y_label: "albedo (1 = all the light)".into(),
            series,
            powers_of_two: false,
            y_range: Some((0.0, 2.2)),
            equal_aspect: false,
            legend: plotters::chart::SeriesLabelPosition::UpperLeft,
        };
        plot::write(&chart, &dir.join("albedo"), (1000, 600))
    }
}

/// Distinct line colours.
const PALETTE: [plotters::style::RGBColor; 10] = [
    plotters::style::RGBColor(120, 120, 120),
    plotters::style::RGBColor(31, 119, 180),
    plotters::style::RGBColor(44, 160, 44),
    plotters::style::RGBColor(214, 39, 40),
    plotters::style::RGBColor(148, 103, 189),
    plotters::style::RGBColor(255, 127, 14),
    plotters::style::RGBColor(140, 86, 75),
    plotters::style::RGBColor(227, 119, 194),
    plotters::style::RGBColor(23, 190, 207),
    plotters::style::RGBColor(188, 189, 34),
];

/// Lobes in the plane of incidence (BRDF Explorer's polar plot): light 45° from the normal, the viewer swept
/// from −90° to 90°, radius π f (n·l) scaled to each lobe's peak.
fn lobe_chart(dir: &Path) -> anyhow::Result<[PathBuf; 2]> {
    let theta_l = 45f64.to_radians();
    let l = DVec3::new(-theta_l.sin(), 0.0, theta_l.cos());
    let base = Material { specular: glam::Vec3::ONE, ..Material::default() };
    let lobes = [
        (Reflection::Lambert, "lambert", base),
        (Reflection::Phong, "phong m_shi = 32", Material { shininess: 32.0, ..base }),
        (Reflection::BlinnPhong, "blinn-phong m_shi = 32", Material { shininess: 32.0, ..base }),
        (Reflection::CookTorrance, "cook-torrance m = 0.3", Material { roughness: 0.3, ..base }),
        (Reflection::Schlick, "schlick m = 0.3", Material { roughness: 0.3, ..base }),
        (Reflection::Gltf, "gltf m = 0.3", Material { roughness: 0.3, ..base }),
    ];
    let mut series: Vec<Series> = lobes
        .iter()
        .map(|(reflection, label, material)| {
            let values: Vec<(f64, f64)> = (0..=360)
                .map(|k| {
                    let theta_v = (-90.0 + f64::from(k) * 0.5).to_radians();
                    let v = DVec3::new(theta_v.sin(), 0.0, theta_v.cos());
                    (
                        theta_v,
                        crate::model::shading::albedo::brdf(*reflection, material, l, v) * std::f64::consts::PI * l.z,
                    )
                })
                .collect();
            let peak = values.iter().map(|v| v.1).fold(0.0, f64::max).max(1e-30);
            Series {
                label: format!("{label} (peak {:.3})", peak),
                colour: colour(*reflection),
                dashed: false,
                points: values.iter().map(|&(t, r)| (r / peak * t.sin(), r / peak * t.cos())).collect(),
            }
        })
        .collect();
    series.push(Series {
        label: "light, 45°".into(),
        colour: plotters::style::RGBColor(160, 160, 160),
        dashed: true,
        points: vec![(0.0, 0.0), (l.x, l.z)],
    });
    let chart = LineChart {
        title: "Lobes in the plane of incidence, each scaled to its peak".into(),
        x_label: "along the surface".into(),
        y_label: "along the normal".into(),
        series,
        powers_of_two: false,
        y_range: None,
        equal_aspect: true,
        legend: plotters::chart::SeriesLabelPosition::UpperLeft,
    };
    plot::write(&chart, &dir.join("lobes"), (900, 600))
}
