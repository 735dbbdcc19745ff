"""Running campaigns: planning trials (plan), where they run (executors), recording them (runner), provenance."""
