//! `ashev modes FILE...`: each variant's ride modes (natural frequency |λ|/2π, damped frequency Im λ/2π,
//! damping ratio, shape label), from the core's eigen-analysis of the linearised model
//! (`ashev_core::sim::modes`, which builds each variant's ride model).
use ashev_core::scenario::Scenario;
use ashev_core::sim::modes;

/// The modes of every variant of `s` as text; a scenario without a road says it has no ride model. A
/// variant whose ride model cannot be built (a step too large for it) is its located error.
pub fn render(s: &Scenario) -> Result<String, ashev_core::Error> {
    let mut out = String::new();
    for v in &s.variants {
        out.push_str(&format!(
            "{} / {} ({})\n",
            s.name,
            v.name,
            v.spec.suspension.describe()
        ));
        match modes::modes(v, &s.base_dir)? {
            None => out.push_str("  no ride model (the scenario has no road)\n"),
            Some(m) if m.is_empty() => {
                out.push_str("  the eigenvalue iteration did not converge: no modes\n")
            }
            Some(m) => {
                let labels: Vec<String> = m.iter().map(modes::label).collect();
                let w = labels.iter().map(String::len).max().unwrap_or(4).max(6);
                out.push_str(&format!(
                    "  {:<w$} {:>10} {:>9} {:>13}\n",
                    "mode", "natural Hz", "damped Hz", "damping ratio"
                ));
                for (mode, label) in m.iter().zip(&labels) {
                    out.push_str(&format!(
                        "  {label:<w$} {:>10.3} {:>9.3} {:>13.3}\n",
                        mode.natural_hz, mode.damped_hz, mode.damping_ratio
                    ));
                }
                for kind in modes::not_oscillating(&m) {
                    out.push_str(&format!(
                        "  {kind:<26} over-damped (real eigenvalues: no oscillation)\n"
                    ));
                }
            }
        }
    }
    Ok(out)
}
