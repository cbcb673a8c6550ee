"""The studies behind RESULTS.md. Each is a script (`python studies/NAME.py`); this file only
lets the tests import them as `from studies import NAME`."""
