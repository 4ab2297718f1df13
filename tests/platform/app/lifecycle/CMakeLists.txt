# Release only (slow): each case runs `aca run` for 1-2.5 s of real time; the code it covers
# (shutdown, heartbeat, segmented SDO) runs under the sanitizers in test_drives and
# test_sim_drives.
aca_test_suite(app_lifecycle LIBS firmware_common LABELS slow)
