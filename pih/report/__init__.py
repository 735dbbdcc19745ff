"""Reports from trial rows and the manifest: summary.csv, report.md, figures, paper sections; no MuJoCo."""
