"""Decision variables, quantities and targets, the NLP and its IPOPT solve."""
