# (no tests in this tier yet)
