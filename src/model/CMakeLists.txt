# sources of src/model are added here
