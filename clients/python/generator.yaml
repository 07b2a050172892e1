# openapi-python-client configuration for the generated-client check (tests/python.sh).
package_name_override: accel_profiles_client
project_name_override: accel-profiles-client
