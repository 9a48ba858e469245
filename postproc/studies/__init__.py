"""The studies: what each one measures and decides, its json and its report section."""
