"""Helpers the tests of several folders share (no tests here): ``browser`` renders an HTML report in
headless Chromium, ``scratch`` writes a test input into a scratch folder."""
