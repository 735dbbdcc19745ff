"""Aggregation of trial rows into summary.csv and report.md; knows nothing about MuJoCo."""
