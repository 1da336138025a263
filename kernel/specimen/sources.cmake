# Sources of the specimen generator (part of aerobpm_kernel).
set(AEROBPM_SPECIMEN_SOURCES
)
