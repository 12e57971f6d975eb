# sources of src/nn are added here
