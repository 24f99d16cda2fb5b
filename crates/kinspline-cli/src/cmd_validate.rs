//! `kinspline validate`: the paper's gold-standard study on the user's own data.

use std::io::Write;

use kinspline_io::output::write_atomically;
use kinspline_io::{read_pose_table, BodyTrack, Input};
use kinspline_validate::study::compare;
use kinspline_validate::{decimate, standard_configurations, Comparison, Configuration, Decimation, Summary};

use crate::errors::CliError;
use crate::spline_args::SplineArgs;

const EXAMPLES: &str = "\
Keeps every K-th pose (and the last) of a densely sampled recording, interpolates the others
and compares with the recording: rotation error (geodesic angle), translation error (distance
of the body origins, in the table's units), and the paper's helical-axis differences relative
to the first pose — φ, t_ham, axis orientation, axis location (Q_L by the paper's rule) — each
as mean ± SD, median and max. Held-out poses whose gold φ is below --axis-min-angle are left
out of the HAM rows and counted. Every standard configuration is compared unless --only is
given (`custom` is the one the spline options describe). Gaps in the gold (irregular times)
are fine: decimation is by row.

Examples:
  kinspline validate gold.csv --decimate 5
  kinspline validate gold.csv --decimate 5 --json results.json
  kinspline validate gold.csv --decimate 5 --only paper,custom --rotation time-aware";

#[derive(clap::Args)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Gold-standard pose table (`-` for standard input).
    pub gold: String,
    /// Keep every K-th pose.
    #[arg(long, short = 'k')]
    pub decimate: usize,
    /// Write the results as JSON here (`-`: standard output, and the tables go to standard error).
    #[arg(long)]
    pub json: Option<String>,
    /// Compare only these configurations (comma-separated names; `custom` = the spline options,
    /// `default` = the automatic choice).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Name of the parameter column.
    #[arg(long, default_value = "time")]
    pub by: String,
    /// Print the tables as Markdown (mean ± SD per measure) instead of text.
    #[arg(long)]
    pub markdown: bool,
    /// Draw the validation plots into this directory: errors[-BODY].svg/.png (error against
    /// time, held-out frames marked) and ham[-BODY].svg/.png (the four HAM differences).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
    /// Length unit for the plots' labels (the table's own unit).
    #[arg(long, default_value = "length units")]
    pub unit: String,
    #[command(flatten)]
    pub spline: SplineArgs,
    #[command(flatten)]
    pub table: crate::table_args::TableArgs,
}

pub fn run(a: Args) -> Result<(), CliError> {
    if a.decimate < 2 {
        return Err(CliError::Usage("--decimate must be at least 2".into()));
    }
    let input = Input::parse(&a.gold);
    let file = input.display_name();
    let table = read_pose_table(&input.read_all()?, &file, &a.table.options(&a.by)?)?;
    crate::table_warnings::warn(&table, &file, &crate::messages::Messages::Stderr);
    let configs = configurations(&a)?;
    let min_angle = a.spline.axis_min_angle.to_radians();
    // The tables go where they do not mix with the JSON.
    let json_to_stdout = a.json.as_deref() == Some("-");
    let mut report: Box<dyn Write> =
        if json_to_stdout { Box::new(std::io::stderr()) } else { Box::new(std::io::stdout()) };
    let mut plot_names = crate::file_names::UniqueNames::default();
    let mut json = String::from("{\n  \"file\": ");
    json.push_str(&json_string(&file));
    json.push_str(&format!(",\n  \"decimate\": {},\n  \"bodies\": [\n", a.decimate));
    for (bi, body) in table.bodies.iter().enumerate() {
        let d = decimate(body.times.len(), a.decimate);
        if d.keys.len() < 2 || d.held_out.is_empty() {
            return Err(CliError::Data(format!(
                "{file}: {} poses are too few to keep every {}th and hold out the rest",
                body.times.len(),
                a.decimate
            )));
        }
        let results = compare_all(&configs, body, &d, min_angle, &file);
        write_report(&mut report, &a, body, &d, &results)?;
        if let Some(dir) = &a.plot {
            write_plots(dir, &a, &input, &file, body, &results, &mut plot_names)?;
        }
        writeln!(report).map_err(report_error)?;
        json.push_str(&body_json(body, &d, &results));
        json.push_str(&format!("{}\n", if bi + 1 < table.bodies.len() { "," } else { "" }));
    }
    json.push_str("  ]\n}\n");
    if let Some(path) = &a.json {
        if path == "-" {
            std::io::stdout().write_all(json.as_bytes()).map_err(|e| CliError::Io(format!("<stdout>: {e}")))?;
        } else {
            write_atomically(std::path::Path::new(path), &[&input], json.as_bytes())?;
        }
    }
    Ok(())
}

/// The configurations to compare: the standard ones, or those `--only` names (`custom` being
/// the one the spline options describe).
fn configurations(a: &Args) -> Result<Vec<Configuration>, CliError> {
    let mut configs = standard_configurations();
    let custom = match a.spline.preset {
        crate::spline_args::Preset::Default | crate::spline_args::Preset::Auto => Configuration::auto(),
        _ => Configuration::fixed("custom", a.spline.options()?),
    };
    a.spline.options()?;
    configs.push(Configuration { name: "custom".into(), ..custom });
    if a.only.is_empty() {
        configs.retain(|c| c.name != "custom");
    } else {
        let only: Vec<String> = a.only.iter().map(|n| configuration_name(n).to_string()).collect();
        for n in &only {
            if !configs.iter().any(|c| &c.name == n) {
                let names: Vec<&str> = configs.iter().map(|c| c.name.as_str()).collect();
                return Err(CliError::Usage(format!("unknown configuration '{n}' (known: {})", names.join(", "))));
            }
        }
        configs.retain(|c| only.contains(&c.name));
    }
    Ok(configs)
}

/// Every configuration compared on one body; one that fails is reported and left out.
fn compare_all(
    configs: &[Configuration],
    body: &BodyTrack,
    d: &Decimation,
    min_angle: f64,
    file: &str,
) -> Vec<Comparison> {
    configs
        .iter()
        .filter_map(|c| match compare(c, &body.times, &body.poses, d, &body.poses[0], min_angle) {
            Ok(r) => Some(r),
            Err(e) => {
                eprintln!("kinspline: {}: configuration {} failed: {e}", body.name.as_deref().unwrap_or(file), c.name);
                None
            }
        })
        .collect()
}

fn report_error(e: std::io::Error) -> CliError {
    CliError::Io(format!("cannot write the report: {e}"))
}

/// One body's heading and table of results.
fn write_report(
    report: &mut dyn Write,
    a: &Args,
    body: &BodyTrack,
    d: &Decimation,
    results: &[Comparison],
) -> Result<(), CliError> {
    let title = body.name.as_deref().map(|n| format!("body {n}: ")).unwrap_or_default();
    writeln!(
        report,
        "{title}{} poses, keys every {}th ({} keys), {} held out",
        body.times.len(),
        a.decimate,
        d.keys.len(),
        d.held_out.len()
    )
    .map_err(report_error)?;
    write!(report, "{}", if a.markdown { render_markdown(results) } else { render(results) }).map_err(report_error)
}

/// One body's validation plots (errors and HAM differences, SVG and PNG) into `dir`.
fn write_plots(
    dir: &std::path::Path,
    a: &Args,
    input: &Input,
    file: &str,
    body: &BodyTrack,
    results: &[Comparison],
    plot_names: &mut crate::file_names::UniqueNames,
) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Io(format!("{}: cannot create directory: {e}", dir.display())))?;
    let suffix = body.name.as_deref().map(|n| format!("-{}", plot_names.file_part(n))).unwrap_or_default();
    let stem = crate::cmd_plot::file_stem(file);
    let what = body.name.as_deref().map(|n| format!("{stem}, body {n}")).unwrap_or_else(|| stem.clone());
    let errors = kinspline_plot::validation::ErrorFigure {
        title: format!("Held-out errors, keys every {}th — {what}", a.decimate),
        unit: a.unit.clone(),
        results: results.to_vec(),
    };
    let bars = kinspline_plot::validation::HamBarsFigure {
        title: format!("Helical-axis differences, keys every {}th — {what}", a.decimate),
        unit: a.unit.clone(),
        results: results.to_vec(),
    };
    for ext in ["svg", "png"] {
        crate::cmd_plot::write_figure(
            &errors,
            &dir.join(format!("errors{suffix}.{ext}")),
            (1200, 800),
            None,
            &[input],
        )?;
        crate::cmd_plot::write_figure(&bars, &dir.join(format!("ham{suffix}.{ext}")), (1200, 800), None, &[input])?;
    }
    Ok(())
}

/// One body's JSON object (without the separator after it), with the default's choice on its
/// keys (issue 12: recorded with the results).
fn body_json(body: &BodyTrack, d: &Decimation, results: &[Comparison]) -> String {
    let kt: Vec<f64> = d.keys.iter().map(|&i| body.times[i]).collect();
    let kp: Vec<_> = d.keys.iter().map(|&i| body.poses[i]).collect();
    let choice = kinspline::selection::choose(&kt, &kp).map(|c| json_string(&c.0)).unwrap_or("null".into());
    let mut json = format!(
        "    {{\"body\": {}, \"poses\": {}, \"keys\": {}, \"held_out\": {}, \"default_choice\": {choice}, \"configurations\": [\n",
        body.name.as_deref().map(json_string).unwrap_or("null".into()),
        body.times.len(),
        d.keys.len(),
        d.held_out.len()
    );
    for (k, r) in results.iter().enumerate() {
        json.push_str(&format!("      {}{}\n", comparison_json(r), if k + 1 < results.len() { "," } else { "" }));
    }
    json.push_str("    ]}");
    json
}

/// A configuration name as the user may write it: `default` is the automatic choice (`auto`).
fn configuration_name(n: &str) -> &str {
    match n {
        "default" => "auto",
        n => n,
    }
}

fn json_string(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        "null".into()
    }
}

fn summary_json(s: &Summary) -> String {
    format!(
        "{{\"n\": {}, \"mean\": {}, \"sd\": {}, \"median\": {}, \"max\": {}}}",
        s.n,
        num(s.mean),
        num(s.sd),
        num(s.median),
        num(s.max)
    )
}

fn comparison_json(c: &Comparison) -> String {
    format!(
        "{{\"name\": {}, \"rotation_deg\": {}, \"translation\": {}, \"phi_deg\": {}, \"t_ham\": {}, \"axis_orientation_deg\": {}, \"axis_location\": {}, \"ham_skipped\": {}}}",
        json_string(&c.name),
        summary_json(&c.rotation_deg),
        summary_json(&c.translation),
        summary_json(&c.phi_deg),
        summary_json(&c.t_ham),
        summary_json(&c.axis_orientation_deg),
        summary_json(&c.axis_location),
        c.ham_skipped
    )
}

/// One line per configuration: mean ± SD (median, max) of each measure.
pub fn render(results: &[Comparison]) -> String {
    let f = |s: &Summary| format!("{:.4} ± {:.4} ({:.4}, {:.4})", s.mean, s.sd, s.median, s.max);
    let mut out = String::new();
    out.push_str(&format!(
        "{:<22} {:>40} {:>40} {:>40} {:>40} {:>40} {:>40} {:>8}\n",
        "configuration",
        "rotation° mean±SD (median, max)",
        "translation",
        "Δφ°",
        "Δt_ham",
        "axis orientation°",
        "axis location",
        "skipped"
    ));
    for c in results {
        out.push_str(&format!(
            "{:<22} {:>40} {:>40} {:>40} {:>40} {:>40} {:>40} {:>8}\n",
            c.name,
            f(&c.rotation_deg),
            f(&c.translation),
            f(&c.phi_deg),
            f(&c.t_ham),
            f(&c.axis_orientation_deg),
            f(&c.axis_location),
            c.ham_skipped
        ));
    }
    out
}

/// A Markdown table: mean ± SD of each measure per configuration.
pub fn render_markdown(results: &[Comparison]) -> String {
    let f = |s: &Summary| format!("{:.4} ± {:.4}", s.mean, s.sd);
    let g = |s: &Summary| format!("{} ± {}", significant(s.mean), significant(s.sd));
    let mut out = String::from(
        "| configuration | rotation (°) | translation | Δφ (°) | Δt_ham | axis orientation (°) | axis location | HAM rows skipped |\n|---|---|---|---|---|---|---|---|\n",
    );
    for c in results {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            c.name,
            f(&c.rotation_deg),
            g(&c.translation),
            f(&c.phi_deg),
            g(&c.t_ham),
            f(&c.axis_orientation_deg),
            g(&c.axis_location),
            c.ham_skipped
        ));
    }
    out
}

/// Four significant digits (as `%.4g` for the magnitudes of length errors).
fn significant(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{v:.decimals$}")
}
