# placeholder: filled by its component
