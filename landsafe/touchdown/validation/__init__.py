"""LEM-4C validation (thesis ch. 4-5): the drop tests of Table 4-2, eq. 5.1/5.2, Table 5-1.

API::

    from landsafe.touchdown.validation import (DROP_TESTS, run_drop_test, drop_test_rows,
                                               correlation, weighted_absolute_error, score_against_csv,
                                               consistency_rows, run_validation)
"""

from landsafe.touchdown.validation.consistency import consistency_rows
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, DropTest, drop_test_rows, run_drop_test
from landsafe.touchdown.validation.scoring import correlation, score_against_csv, weighted_absolute_error
from landsafe.touchdown.validation.stage import run_validation

__all__ = ["DROP_TESTS", "DropTest", "run_drop_test", "drop_test_rows", "correlation", "weighted_absolute_error",
           "score_against_csv", "consistency_rows", "run_validation"]
