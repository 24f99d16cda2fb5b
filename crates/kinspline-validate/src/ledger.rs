//! The peers' ledger of the generated families: the Python peers' pooled mean errors, written
//! by `scripts/peers.py --ledger` and committed (`tests/data/families_peers.csv`), so the tests
//! compare with them without Python.

/// One ledger row: a peer method's pooled mean errors on one family.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerRow {
    /// Family name ([`crate::families::Family::name`]).
    pub family: String,
    /// Peer method.
    pub method: String,
    /// Mean rotation error (degrees).
    pub rotation_deg: f64,
    /// Mean translation error (mm).
    pub translation: f64,
    /// Number of predicted poses.
    pub count: usize,
}

/// Parses the ledger (`family,method,rotation_deg_mean,translation_mean,count` with a header).
/// An error names the line and what was wrong.
pub fn parse(text: &str) -> Result<Vec<PeerRow>, String> {
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 5 {
            return Err(format!("ledger line {}: {} fields, expected 5", i + 1, f.len()));
        }
        let num = |k: usize| f[k].parse::<f64>().map_err(|e| format!("ledger line {}, column {}: {e}", i + 1, k + 1));
        rows.push(PeerRow {
            family: f[0].into(),
            method: f[1].into(),
            rotation_deg: num(2)?,
            translation: num(3)?,
            count: f[4].parse().map_err(|e| format!("ledger line {}, column 5: {e}", i + 1))?,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    #[test]
    fn parses_rows_and_names_bad_lines() {
        let rows = super::parse("family,method,r,t,n\nct,slerp + linear,1.5,2.5,10\n").unwrap();
        assert_eq!(rows[0].method, "slerp + linear");
        assert_eq!((rows[0].rotation_deg, rows[0].count), (1.5, 10));
        let e = super::parse("h\nct,m,x,2,3\n").unwrap_err();
        assert!(e.contains("line 2, column 3"), "{e}");
    }
}
