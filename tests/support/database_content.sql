-- Every row of a primgrasp grasp database in a canonical order, ids and timings left out: two
-- databases with the same content give the same rows whatever order they were written in.
-- Read by tests/cli/batch_test.cpp and tests/slurm/slurm_batch_test.sh.
SELECT s.json, i.path, i.content_hash, i.status, i.error, i.result_json, o.position, o.name,
       o.mass, o.volume, o.com_x, o.com_y, o.com_z, o.max_radius, o.primitives_json, g.rank,
       g.method, g.pregrasp, g.px, g.py, g.pz, g.qx, g.qy, g.qz, g.qw, g.approach_json,
       g.dofs_json, g.joints_json, g.epsilon, g.volume, g.force_closure, g.contacts_json,
       g.lift_json
FROM inputs i JOIN settings s ON s.id = i.settings_id
     LEFT JOIN objects o ON o.input_id = i.id
     LEFT JOIN grasps g ON g.object_id = o.id
ORDER BY s.json, i.content_hash, o.position, g.rank;
