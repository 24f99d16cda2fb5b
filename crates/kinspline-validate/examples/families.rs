//! The generated families of issue 12 (`kinspline_validate::families`):
//!
//! * `families write DIR` writes each family as a pose table `DIR/NAME.csv` and prints
//!   `NAME PEERS-ARGS` per line (the protocol in `scripts/peers.py`'s flags);
//! * `families table LEDGER` prints, per family, the Markdown table of the default (with its
//!   choice), every fixed kinspline configuration, slerp + linear and the peers of the ledger;
//! * `families seeds N [FIRST]` prints, for every generator at the `N` seeds from `FIRST`
//!   (default `FRESH_SEED`), which the default was not tuned on, the default's ratios to the
//!   floor and to the best fixed configuration (Markdown).

use kinspline_validate::families::{all, evaluate, fixed_configurations, fresh, to_csv, Method, FRESH_SEED};
use kinspline_validate::Configuration;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["write", dir] => {
            std::fs::create_dir_all(dir)?;
            for f in all() {
                std::fs::write(format!("{dir}/{}.csv", f.name), to_csv(&f))?;
                println!("{} {}", f.name, f.protocol.peers_args());
            }
        }
        ["table", ledger] => {
            let peers = kinspline_validate::ledger::parse(&std::fs::read_to_string(ledger)?)?;
            for f in all() {
                println!("### {} — {}\n", f.name, f.description);
                println!("| method | rotation (°) | translation (mm) |\n|---|---|---|");
                let auto = evaluate(&f, &Method::Spline(Configuration::auto()))?;
                println!(
                    "| **default** ({}) | {:.4} | {:.4} |",
                    auto.choices.join(", "),
                    auto.rotation_deg,
                    auto.translation
                );
                let mut methods: Vec<(String, Method)> =
                    fixed_configurations().into_iter().map(|c| (c.name.clone(), Method::Spline(c))).collect();
                methods.push(("slerp + linear (kinspline-validate)".into(), Method::SlerpLinear));
                for (name, m) in methods {
                    let o = evaluate(&f, &m)?;
                    println!("| {name} | {:.4} | {:.4} |", o.rotation_deg, o.translation);
                }
                for p in peers.iter().filter(|p| p.family == f.name) {
                    println!("| {} (Python) | {:.4} | {:.4} |", p.method, p.rotation_deg, p.translation);
                }
                println!();
            }
        }
        ["seeds", n] => fresh_seeds(n.parse()?, FRESH_SEED)?,
        ["seeds", n, first] => fresh_seeds(n.parse()?, first.parse()?)?,
        _ => return Err("usage: families write DIR | families table LEDGER | families seeds N [FIRST]".into()),
    }
    Ok(())
}

/// Every family generator at `n` seeds it was never tuned on ([`fresh`]): the default's ratio
/// to the floor (slerp + linear, rotation and translation; the paper's rotation) and to the best
/// fixed configuration of each part.
fn fresh_seeds(n: u64, first: u64) -> Result<(), Box<dyn std::error::Error>> {
    println!("| family | seed | default / slerp + linear (rotation, translation) | default / paper (rotation) | default / best fixed: rotation (best) | translation (best) | the default's choices |");
    println!("|---|---|---|---|---|---|---|");
    for seed in first..first + n {
        for f in fresh(seed) {
            let auto = evaluate(&f, &Method::Spline(Configuration::auto()))?;
            let floor = evaluate(&f, &Method::SlerpLinear)?;
            let (mut br, mut bt) = ((f64::INFINITY, String::new()), (f64::INFINITY, String::new()));
            let mut paper = f64::NAN;
            for c in fixed_configurations() {
                // A fixed configuration that cannot be built on this instance (the C² iteration on
                // a CT-like series' huge steps) is left out of the comparison, and said so.
                let o = match evaluate(&f, &Method::Spline(c.clone())) {
                    Ok(o) => o,
                    Err(e) => {
                        eprintln!("{} at seed {seed}: {} not compared ({e})", f.name, c.name);
                        continue;
                    }
                };
                if c.name == "paper" {
                    paper = o.rotation_deg;
                }
                if o.rotation_deg < br.0 {
                    br = (o.rotation_deg, c.name.clone());
                }
                if o.translation < bt.0 {
                    bt = (o.translation, c.name.clone());
                }
            }
            println!(
                "| {} | {} | {:.3}, {:.3} | {:.3} | {:.3} ({}) | {:.3} ({}) | {} |",
                f.name,
                seed,
                auto.rotation_deg / floor.rotation_deg,
                auto.translation / floor.translation,
                auto.rotation_deg / paper,
                auto.rotation_deg / br.0,
                br.1,
                auto.translation / bt.0,
                bt.1,
                auto.choices.iter().map(|c| c.trim_start_matches("auto:")).collect::<Vec<_>>().join(", ")
            );
        }
    }
    Ok(())
}
