"""Benchmark suites, scoring rules, code sources and ``roslm eval``."""
