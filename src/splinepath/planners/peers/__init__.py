"""Other projects' planners behind our interface: OMPL's (the ``compare`` extra) and Drake's GCS
(the ``gcs`` extra)."""
