humanav_test(test_dds SOURCES test_dds.cpp test_message.cpp DEPS humanav_dds humanav_contract LABELS unit)
humanav_test(test_params SOURCES test_params.cpp DEPS humanav_runtime LABELS unit)
humanav_test(test_process SOURCES test_process.cpp DEPS humanav_process LABELS unit)
humanav_test(test_stream_statistics SOURCES test_stream_statistics.cpp DEPS humanav_stream_monitor humanav_test_pattern LABELS unit)
