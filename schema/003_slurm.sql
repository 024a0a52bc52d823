-- Batch executors: the index of an attempt inside its Slurm job array (external_id holds
-- "ARRAYJOB_INDEX"; NULL for attempts submitted alone and for local processes).
ALTER TABLE attempts ADD COLUMN array_index INTEGER;
