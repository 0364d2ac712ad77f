# properties
