"""Paper-specific report sections, each registered by the strategy name it reports on (`pih.report_sections`)."""
