# A name and a number: one entry of a JSON object in the run log (e.g. weights, cost_by_family).
string name
float64 value
