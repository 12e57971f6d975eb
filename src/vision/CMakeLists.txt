# sources of src/vision are added here
