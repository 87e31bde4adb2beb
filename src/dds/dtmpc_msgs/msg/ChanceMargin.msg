# One chance-constraint row (g_chn) at one support point: its margin -g [m], >= 0 when it holds.
string constraint
int32 index
float64 margin_m
