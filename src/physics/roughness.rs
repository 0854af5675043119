//! Road irregularity r(x): the road surface elevation above its nominal line (m, positive up),
//! entering the contact springs as in the paper's Eqs. 13 and 26.
use super::error::PhysicsError;

/// A road profile r(x).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum RoadProfile {
    /// r = 0 everywhere (the default).
    #[default]
    Flat,
    /// A table of (x, r) points with strictly increasing x, interpolated linearly; r = 0
    /// outside the table.
    Table {
        /// Abscissae (m), strictly increasing.
        x: Vec<f64>,
        /// Elevations (m, up).
        r: Vec<f64>,
    },
}

impl RoadProfile {
    /// A table profile, checked: equal lengths, at least two points, finite values, strictly
    /// increasing x.
    pub fn table(x: Vec<f64>, r: Vec<f64>) -> Result<Self, PhysicsError> {
        let bad = |reason: String| Err(PhysicsError::BadProfile { reason });
        if x.len() != r.len() {
            return bad(format!("{} abscissae but {} elevations", x.len(), r.len()));
        }
        if x.len() < 2 {
            return bad(format!("needs at least two points, got {}", x.len()));
        }
        if let Some(i) = (0..x.len()).find(|&i| !x[i].is_finite() || !r[i].is_finite()) {
            return bad(format!("point {} is not finite: ({}, {})", i + 1, x[i], r[i]));
        }
        if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1]) {
            return bad(format!("x must increase strictly: x[{}] = {} after {}", i + 1, x[i], x[i - 1]));
        }
        Ok(RoadProfile::Table { x, r })
    }

    /// Parses a two-column text table `x, r` (comma, semicolon, tab or space separated; lines
    /// starting with `#` and blank lines are skipped; one header line of non-numbers is allowed).
    pub fn parse_csv(text: &str) -> Result<Self, PhysicsError> {
        let (mut xs, mut rs) = (Vec::new(), Vec::new());
        let mut header_seen = false;
        for (line_no, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let mut fields = line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|f| !f.is_empty());
            let (a, b) = match (fields.next(), fields.next()) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(PhysicsError::BadProfile {
                        reason: format!("line {}: expected two columns x, r", line_no + 1),
                    })
                }
            };
            match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(x), Ok(r)) => {
                    xs.push(x);
                    rs.push(r);
                }
                _ if !header_seen && xs.is_empty() => header_seen = true,
                _ => {
                    return Err(PhysicsError::BadProfile {
                        reason: format!("line {}: '{}' is not two numbers", line_no + 1, line),
                    })
                }
            }
        }
        Self::table(xs, rs)
    }

    /// The elevation r(x) (m, up).
    pub fn elevation(&self, at: f64) -> f64 {
        match self {
            RoadProfile::Flat => 0.0,
            RoadProfile::Table { x, r } => {
                let n = x.len();
                if at < x[0] || at > x[n - 1] {
                    return 0.0;
                }
                // First index with x > at, so that x[i-1] <= at < x[i].
                let i = x.partition_point(|&xi| xi <= at).clamp(1, n - 1);
                let t = (at - x[i - 1]) / (x[i] - x[i - 1]);
                r[i - 1] + t * (r[i] - r[i - 1])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_linearly_and_is_zero_outside() {
        let p = RoadProfile::parse_csv("# x r\nx,r\n0, 0\n1, 0.01\n3, -0.01\n").unwrap();
        assert_eq!(p.elevation(-1.0), 0.0);
        assert!((p.elevation(0.5) - 0.005).abs() < 1e-15);
        assert!((p.elevation(2.0) - 0.0).abs() < 1e-15);
        assert!((p.elevation(3.0) + 0.01).abs() < 1e-15);
        assert_eq!(p.elevation(3.5), 0.0);
    }

    #[test]
    fn malformed_tables_are_rejected() {
        assert!(RoadProfile::parse_csv("0,0\n0,1\n").is_err());
        assert!(RoadProfile::parse_csv("0,0\n").is_err());
        assert!(RoadProfile::parse_csv("0,0\n1,abc\n").is_err());
        assert!(RoadProfile::table(vec![0.0, f64::NAN], vec![0.0, 0.0]).is_err());
    }
}
