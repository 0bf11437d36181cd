model M
  Pin p;
equation
  connect(p);
end M;
