"""The PNG plots of an fdem run (apps/scripts/plot_run.py, plot_joint.py): reading the results
(results, columns), every run's plots (plate), the lap joint's (joint), the commands (cli)."""
