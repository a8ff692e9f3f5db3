"""The AutoML campaign orchestrator, the trainer and the `automl` command line."""

import starter_kit  # noqa: F401  (sizes the thread pools to this process's cores before torch loads)
