# g_crc at one support point: the smallest normalised distance D of eq:collision_ellipse (> 1 clear).
int32 index
float64 min_distance
