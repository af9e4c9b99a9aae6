"""A tally of named checks for the Python test scripts run by CTest (test_h5py_reads.py,
test_checksum_stream.py): each failed check prints one line; the script prints the counts and
exits 1 when any failed."""


class Tally:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, condition, what):
        if condition:
            self.passed += 1
        else:
            self.failed += 1
            print(f"FAILED: {what}")

    def summary(self, prefix=""):
        """Prints "N passed, M failed" and returns the exit code, 0 or 1."""
        print(f"{prefix}{self.passed} passed, {self.failed} failed")
        return 1 if self.failed else 0
