automoma_add_test(NAME dataset_test SOURCES episode_file_test.cc LIBS automoma_dataset nlohmann_json::nlohmann_json
  LABELS dataset)
automoma_add_test(NAME dataset_job_test SOURCES job_test.cc LIBS automoma_dataset LABELS dataset)
automoma_add_test(NAME dataset_pipeline_test SOURCES pipeline_test.cc LIBS automoma_dataset LABELS dataset)
# The output folder as a held descriptor: planted links, no content echo, the job lock (issue #14).
automoma_add_test(NAME dataset_output_dir_test SOURCES output_dir_test.cc LIBS automoma_dataset
  LABELS dataset)
# `automoma generate` as a child process: SIGKILL mid-run, --resume, compare (needs the CLI).
if(TARGET automoma)
  automoma_add_test(NAME dataset_generate_cli_test SOURCES generate_cli_test.cc LIBS automoma_dataset
    nlohmann_json::nlohmann_json LABELS dataset)
  add_dependencies(dataset_generate_cli_test automoma)
endif()
# The pipeline with the real engine/tasks planner (one unit, two items).
automoma_add_test(NAME dataset_task_planner_test SOURCES task_planner_test.cc LIBS automoma_dataset_tasks
  LABELS dataset)
# A grasp-switching unit (dishwasher, two grasps) with the real planner; re-validated per segment.
automoma_add_test(NAME dataset_grasp_switch_job_test SOURCES grasp_switch_job_test.cc LIBS automoma_dataset_tasks
  nlohmann_json::nlohmann_json LABELS dataset)
# Object-pose tasks (push the chair, carry the box) with the real planner; re-validated, independent FK, h5py.
automoma_add_test(NAME dataset_pose_job_test SOURCES pose_job_test.cc LIBS automoma_dataset_tasks
  nlohmann_json::nlohmann_json LABELS dataset)
# Every job in configs/jobs, generated in-process and re-checked by an
# independent PyKDL + h5py checker that reads only the URDFs, YAMLs and HDF5;
# the default job also shows that a tampered copy is flagged.
if(TARGET automoma)
  file(GLOB automoma_jobs ${PROJECT_SOURCE_DIR}/configs/jobs/*.yaml)
  foreach(job IN LISTS automoma_jobs)
    get_filename_component(job_name ${job} NAME_WE)
    set(extra)
    if(job_name STREQUAL "default")
      set(extra --tamper)
    endif()
    add_test(NAME dataset_kdl_check_${job_name}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_jobs_kdl.sh $<TARGET_FILE:automoma> ${extra} ${job})
    set_tests_properties(dataset_kdl_check_${job_name} PROPERTIES LABELS "dataset;independent" TIMEOUT 900)
  endforeach()
endif()
