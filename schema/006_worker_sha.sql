-- The SHA-256 of the worker binary each attempt ran (exec/worker_binary.hpp); NULL for
-- attempts recorded before it was kept, and for executors that run a given path (Slurm).
ALTER TABLE attempts ADD COLUMN worker_sha TEXT;
