//! The generated families of issue 12 (`kinspline_validate::families`):
//!
//! * `families write DIR` writes each family as a pose table `DIR/NAME.csv` and prints
//!   `NAME PEERS-ARGS` per line (the protocol in `scripts/peers.py`'s flags);
//! * `families table LEDGER` prints, per family, the Markdown table of the default (with its
//!   choice), every fixed kinspline configuration, slerp + linear and the peers of the ledger.

use kinspline_validate::families::{all, evaluate, fixed_configurations, to_csv, Method};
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
        _ => return Err("usage: families write DIR | families table LEDGER".into()),
    }
    Ok(())
}
