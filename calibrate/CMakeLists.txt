# populated later
