# Unit tests of the localization library (thesis 4.2) and map_server on synthetic maps
# (label: localization). test_localizer drives the whole filter in a known room.
humanav_test(test_localization_models SOURCES test_models.cpp DEPS humanav_localization LABELS "unit;localization")
humanav_test(test_localization_ray_cast_map SOURCES test_ray_cast_map.cpp DEPS humanav_localization LABELS "unit;localization")
humanav_test(test_localization_localizer SOURCES test_localizer.cpp DEPS humanav_localization LABELS "unit;localization")
humanav_test(test_map_source SOURCES test_map_source.cpp DEPS humanav_map_server LABELS "unit;localization")
