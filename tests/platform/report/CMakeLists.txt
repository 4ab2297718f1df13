aca_test_suite(report LIBS platform_report)
